#pragma once
// The run folder: created (or refused) before anything runs; every file in it is written
// atomically (io/output_file.hpp), so a crash never leaves half a file.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "engine/engine.hpp"
#include "io/output_file.hpp"
#include "io/state_file.hpp"

namespace chute {

struct RunFolderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Creates dir; an existing non-empty dir is refused unless force. Checks it is writable and
// has room for bytes_needed (the run's estimated output), so a full disk is found before the
// run starts rather than at its end.
void prepare_run_folder(const std::string& dir, bool force, std::uint64_t bytes_needed = 0);
// Everything prepare_run_folder checks, without making the folder: the folder it would be made
// in is tried with a probe folder and a probe file, both removed (`chutelab check`, and `run`
// before its setup).
void check_run_folder(const std::string& dir, bool force, std::uint64_t bytes_needed = 0);
// The writability and free-space check alone (for a folder that exists: a resumed run).
void check_output_space(const std::string& dir, std::uint64_t bytes_needed);
void write_state_atomic(const std::string& path, const EngineState& s, const StateMeta& meta);

}  // namespace chute
