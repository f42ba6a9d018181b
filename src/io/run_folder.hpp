#pragma once
// The run folder: created (or refused) before anything runs; every file in it is written
// atomically (temporary file, flush, rename), so a crash never leaves half a file.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "engine/engine.hpp"
#include "io/state_file.hpp"

namespace chute {

struct RunFolderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Creates dir; an existing non-empty dir is refused unless force. Checks it is writable and
// has room for bytes_needed (the run's estimated output), so a full disk is found before the
// run starts rather than at its end.
void prepare_run_folder(const std::string& dir, bool force, std::uint64_t bytes_needed = 0);
// The writability and free-space check alone (for a folder that exists: a resumed run).
void check_output_space(const std::string& dir, std::uint64_t bytes_needed);
void write_text_atomic(const std::string& path, const std::string& text);
void write_state_atomic(const std::string& path, const EngineState& s, const StateMeta& meta);

}  // namespace chute
