#include "run/run_checkpoints.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/guarded_read.hpp"
#include "io/output_file.hpp"

namespace chute {

namespace fs = std::filesystem;

RunCheckpoints::RunCheckpoints(const std::string& run_dir, std::size_t keep, RunRecord record,
                               const Engine& e, std::vector<const Checkpointable*> observers)
    : dir_(folder(run_dir)), keep_(keep), record_(std::move(record)), e_(e), observers_(std::move(observers)),
      cpu0_(process_cpu_seconds()), wall0_(std::chrono::steady_clock::now()) {}

void RunCheckpoints::write(const RunnerPosition& p) {
  RunRecord r = record_;
  r.stage = static_cast<std::int64_t>(p.stage);
  r.stage_start_step = p.stage_start_step;
  r.stage_end = p.stage_end;
  r.theta_deg = p.theta_deg;
  r.cpu_s += process_cpu_seconds() - cpu0_;
  r.wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
  const std::string file = dir_ + "/" + checkpoint_file_name(e_.step());
  try {
    std::error_code ec;
    fs::create_directories(dir_, ec);
    write_checkpoint(file, e_.state(), r, observers_);
    last_ = file;
    last_step_ = e_.step();
    prune_checkpoints(dir_, keep_);
  } catch (const DiskFullError&) {
    throw;  // stops the run (exit 5); the newest complete checkpoint is still there
  } catch (const std::exception& e) {
    std::fprintf(stderr, "warning: %s; the run goes on\n", e.what());
  }
}

namespace {
std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream o;
  o << f.rdbuf();
  return o.str();
}

// "line 12: 'k_n = 5600.0' here, 'k_n = 5000.0' in the checkpoint".
std::string first_difference(const std::string& here, const std::string& there) {
  std::istringstream a(here), b(there);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ga = static_cast<bool>(std::getline(a, la)), gb = static_cast<bool>(std::getline(b, lb));
    if (!ga && !gb) return "they differ";
    if (!ga) la = "(end)";
    if (!gb) lb = "(end)";
    if (la != lb || !ga || !gb)
      return "first difference at line " + std::to_string(line) + ": '" + la + "' vs '" + lb + "' in the checkpoint";
  }
}
// Reads a checkpoint, first in a child process: a file with a valid seal that libhdf5 still
// cannot parse (one forged or written by something else) ends as an error, not a crash.
void open_checked(const std::string& path, std::unique_ptr<CheckpointReader>& r) {
  try {
    probe_read(path, [&] {
      CheckpointReader probe(path);
      (void)probe;
    });
  } catch (const GuardedReadError& e) {
    const std::string m = e.what();
    throw CheckpointError(m.rfind("checkpoint", 0) == 0 ? m : "checkpoint refused: " + m);
  }
  r = std::make_unique<CheckpointReader>(path);
}
}  // namespace

std::unique_ptr<CheckpointReader> open_resume_checkpoint(const std::string& run_dir,
                                                         const std::string& scene_toml) {
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec)) throw ResumeError("run folder '" + run_dir + "' does not exist");
  const std::string scene_file = run_dir + "/scene.toml";
  if (!fs::is_regular_file(scene_file, ec))
    throw ResumeError("'" + run_dir + "' has no scene.toml: it is not a ChuteLab run folder");
  if (fs::is_regular_file(run_dir + "/summary.json", ec)) {
    const auto sum = nlohmann::json::parse(read_text(run_dir + "/summary.json"), nullptr, false);
    if (!sum.is_discarded() && sum.is_object() && sum.value("interrupted", true) == false)
      throw ResumeError("the run in '" + run_dir + "' has finished (see its summary.json); nothing to resume");
  }
  const auto all = list_checkpoints(RunCheckpoints::folder(run_dir));
  if (all.empty())
    throw ResumeError("run folder '" + run_dir + "' has no checkpoint to resume from (" +
                      RunCheckpoints::folder(run_dir) + "/ckpt-*.h5); start the run again with --force");
  // The newest is used or refused, never skipped: an atomic write cannot leave a damaged
  // newest checkpoint, so one that is damaged needs a person's look (docs/reliability.md).
  std::unique_ptr<CheckpointReader> r;
  try {
    open_checked(all.front(), r);
  } catch (const std::exception& e) {
    std::string hint;
    for (std::size_t k = 1; k < all.size() && hint.empty(); ++k) {
      try {
        std::unique_ptr<CheckpointReader> older;
        open_checked(all[k], older);
        hint = "; to resume from the older checkpoint " + all[k] + ", move " + all.front() + " out of " +
               RunCheckpoints::folder(run_dir);
      } catch (const std::exception&) {
      }
    }
    throw ResumeError(e.what() + hint);
  }
  const std::string here = read_text(scene_file);
  if (here != r->run().scene_toml)
    throw ResumeError("checkpoint '" + all.front() + "' refused: it was written for a different scene than " +
                      scene_file + " (" + first_difference(here, r->run().scene_toml) + ")");
  if (!scene_toml.empty() && scene_toml != r->run().scene_toml)
    throw ResumeError("checkpoint '" + all.front() + "' refused: it was written for a different scene than the one given (" +
                      first_difference(scene_toml, r->run().scene_toml) + ")");
  return r;
}

}  // namespace chute
