// `chutelab bench-worker SCENE`: ChuteLab's side of the benchmark, run as its own process so its
// memory and time are measured like the peers'. Loads the scene's initial state, builds the
// engine (neighbour list and setup forces, not timed), then times `steps` steps of one stage
// through the ordinary Run, with a kinetic-energy trace and optionally the scene's observers.
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

#include "bench/bench_worker.hpp"
#include "io/output_file.hpp"
#include "run/configure.hpp"
#include "run/exit_codes.hpp"
#include "run/run.hpp"

namespace chute {

namespace fs = std::filesystem;

namespace {

long current_rss_kb() {
  std::ifstream f("/proc/self/statm");
  long pages_total = 0, pages_rss = 0;
  f >> pages_total >> pages_rss;
  return pages_rss * (::sysconf(_SC_PAGESIZE) / 1024);
}

// Kinetic energy every `every` steps: the physics check against the peers.
class KeTrace : public Observer {
 public:
  explicit KeTrace(std::int64_t every) : every_(every) {}
  const char* name() const override { return "ke_trace"; }
  std::int64_t interval() const override { return every_; }
  void observe(const Snapshot& s) override { trace.emplace_back(s.step, kinetic_energy(s.grains)); }
  std::vector<std::pair<std::int64_t, double>> trace;

 private:
  std::int64_t every_;
};

}  // namespace

int bench_worker(const WorkerArgs& a) {
  try {
    const long rss0 = current_rss_kb();
    // Output-cost runs: frames evenly over the timed steps (the interval is a scene key in time).
    std::vector<std::string> sets;
    auto every = [&](int frames) {
      const Scene s = Scene::from_file(a.scene);
      char b[64];
      std::snprintf(b, sizeof b, "%.17g", double(a.steps) * chute_config(s).model.dt / frames);
      return std::string(b);
    };
    if (a.vtu_frames > 0) sets.push_back("output.vtk_interval=" + every(a.vtu_frames));
    if (a.png_frames > 0) sets.push_back("output.snapshot_interval=" + every(a.png_frames));
    RunArgs ra;
    ra.scene = a.scene;
    ra.sets = sets;
    ra.threads = a.threads;
    ra.quiet = true;
    RunOptions ro;
    ro.folder = false;  // the worker's result is its json; observers write into obs_dir
    ro.scene_observers = a.observers;
    ro.stage_judge = false;
    ro.checkpoints = false;
    ro.progress = false;
    if (a.observers) {
      ra.out = a.json + ".observers";
      fs::create_directories(ra.out);
    }
    Run run(ra, ro);
    Engine& e = run.engine();
    const ChuteConfig& cfg = run.config();
    const double theta = run.scene().num("flow.theta_deg");
    run.set_stages({Stage{"bench", theta, double(a.steps) * cfg.model.dt, true, StageEnd::Duration}});

    const std::int64_t step0 = e.step();
    KeTrace ke(a.ke_every);
    ke.trace.emplace_back(e.step(), kinetic_energy(e.grains()));
    run.add(&ke);
    struct rusage ru0 {}, ru {};
    long rss1 = 0;
    run.on_steps_done([&](const RunOutcome&) {
      rss1 = current_rss_kb();
      ::getrusage(RUSAGE_SELF, &ru);
    });
    ::getrusage(RUSAGE_SELF, &ru0);
    const RunResult result = run.execute();
    if (result.status != RunStatus::Done) return report_result(result);
    const RunOutcome& out = result.outcome;

    nlohmann::json j;
    j["steps"] = e.step() - step0;
    j["wall_s"] = out.wall_s;
    auto secs = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
    j["cpu_s"] = secs(ru.ru_utime) + secs(ru.ru_stime) - secs(ru0.ru_utime) - secs(ru0.ru_stime);
    j["grains"] = e.grains().size();
    j["frozen"] = e.grains().count_fixed();
    j["threads"] = a.threads;
    j["dt"] = cfg.model.dt;
    j["particle_steps_per_s"] = out.particle_steps_per_s;
    j["tau_per_s"] = double(e.step() - step0) * cfg.model.dt / out.wall_s;
    j["neighbor_builds"] = e.neighbor_builds();
    {
      std::size_t touching = 0;
      for (auto t : e.pairs().touching) touching += t;
      j["pairs"] = e.pairs().size();
      j["touching_pairs"] = touching;
    }
    j["engine_bytes"] = double(e.memory_bytes());
    if (const StepProfile* p = e.step_profile()) {  // CHUTELAB_STEP_PROFILE=1: where the steps' time went
      nlohmann::json jp;
      jp["outside_s"] = p->outside_s;
      jp["teams"] = p->teams;
      jp["builds"] = p->builds;
      jp["team_builds"] = p->team_builds;
      for (const auto& t : p->threads)
        jp["threads"].push_back({{"steps", t.steps}, {"force_s", t.force}, {"update_s", t.update},
                                 {"halo_wait_s", t.halo_wait}, {"barrier_s", t.barrier}, {"rebuild_s", t.rebuild},
                                 {"cpu_force_s", t.cpu_force}, {"cpu_update_s", t.cpu_update},
                                 {"cpu_halo_s", t.cpu_halo}, {"cpu_rebuild_s", t.cpu_rebuild},
                                 {"halo_grains", t.halo_grains}, {"shared_grains", t.shared_grains}});
      j["step_profile"] = jp;
    }
    j["rss_growth_kb"] = double(rss1 - rss0);
    j["peak_rss_kb"] = ru.ru_maxrss;
    auto names = nlohmann::json::array();
    for (auto& o : run.scene_observers()) names.push_back(o->name());
    j["observers"] = names;
    if (a.vtu_frames > 0 || a.png_frames > 0) j["frames"] = a.vtu_frames > 0 ? a.vtu_frames : a.png_frames;
    auto trace = nlohmann::json::array();
    for (auto& [s, k] : ke.trace) trace.push_back({s, k});
    j["ke"] = trace;
    write_text_atomic(a.json, j.dump() + "\n");  // the parent never reads half a result
    return 0;
  } catch (...) {
    return report_failure(std::current_exception());
  }
}

}  // namespace chute
