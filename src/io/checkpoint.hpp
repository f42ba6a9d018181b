#pragma once
// Checkpoints: a ChuteLab state file (io/state_file: grains with forces, the pair list with
// history / touching / sliding, positions at the last neighbour build, clock, energy tallies)
// plus what the run around the engine needs to continue exactly: the protocol position, the
// resolved scene, the seed and thread count, and every observer's accumulators. Written to a
// temporary file, sealed (io/file_seal), fsynced and renamed, so a crash never leaves half a
// checkpoint under a checkpoint's name. Format and policy: docs/reliability.md.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/engine.hpp"
#include "io/h5file.hpp"
#include "engine/checkpointable.hpp"

namespace chute {

inline constexpr std::int64_t kCheckpointFormatVersion = 1;

// Why a checkpoint cannot be used (names the file and the reason).
struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The run around the engine state.
struct RunRecord {
  std::string scene_toml;      // the resolved scene (compared on resume)
  std::uint64_t seed = 0;
  std::int64_t threads = 1;    // bit-identical continuation needs the same count
  std::int64_t stage = 0;      // protocol position: current stage (already begun)
  std::int64_t stage_start_step = 0;
  std::vector<std::string> stage_end;  // how each finished stage ended
  Box box;
  double theta_deg = 0.0;      // the chute's inclination at the checkpoint
  double z_base = 0.0;
  std::string base_source;     // facts of the run's start, for summary.json
  double base_build_s = 0.0;
  std::int64_t resumes = 0;    // how often the run was continued before this checkpoint
  // CPU and wall seconds the run's processes spent up to this checkpoint (its run loops): a
  // resumed run's summary adds its own, so that cpu_s is what the run cost. Checkpoints written
  // before 2026-12-24 lack them (read as 0).
  double cpu_s = 0.0, wall_s = 0.0;
};

// Writes the checkpoint at path atomically (io/output_file: a temporary first, removed on
// failure; DiskFullError when the disk is full, the older checkpoints untouched).
// What accumulates (the observers) is saved under /observers/<name>/; two may not share a name.
void write_checkpoint(const std::string& path, const EngineState& s, const RunRecord& run,
                      const std::vector<const Checkpointable*>& observers);

// Verifies the seal, the format and its version, then reads. Every failure is a
// CheckpointError that names the file and says what is wrong.
class CheckpointReader {
 public:
  explicit CheckpointReader(const std::string& path);
  const RunRecord& run() const { return run_; }
  EngineState& state() { return state_; }
  std::vector<std::string> observer_names() const { return observers_; }
  // Restores o from its saved accumulators; throws if the checkpoint has none for it.
  void load(Checkpointable& o);
  // The observers must be exactly those saved (same names, any order).
  void load_all(const std::vector<Checkpointable*>& obs);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  H5File f_;
  RunRecord run_;
  EngineState state_;
  std::vector<std::string> observers_;
};

// "ckpt-000000012345.h5": the step, zero-padded so names sort by step.
std::string checkpoint_file_name(std::int64_t step);
// Checkpoint files of a folder (temporary files ignored), newest (highest step) first.
std::vector<std::string> list_checkpoints(const std::string& dir);
// Deletes all but the newest keep checkpoints of dir, and stale temporary files.
void prune_checkpoints(const std::string& dir, std::size_t keep);

}  // namespace chute
