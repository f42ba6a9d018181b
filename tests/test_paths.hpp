#pragma once
// Where the tests find the binary, the scenes and the source tree. Defined in test_paths.cpp, the
// one test file compiled with these paths, so that every other test object is the same in every
// checkout (ccache then shares them between worktrees).
namespace test_paths {
extern const char* const binary;      // the chutelab executable built beside the tests
extern const char* const scenes;      // <source>/scenes
extern const char* const source_dir;  // the source tree
}  // namespace test_paths
