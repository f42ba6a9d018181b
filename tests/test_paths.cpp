#include "test_paths.hpp"

namespace test_paths {
const char* const binary = CHUTELAB_BINARY;
const char* const scenes = CHUTELAB_SCENES;
const char* const source_dir = CHUTELAB_SOURCE_DIR;
}  // namespace test_paths
