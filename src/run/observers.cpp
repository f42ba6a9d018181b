#include "run/observers.hpp"

#include <algorithm>
#include <cmath>

#include "io/observer_files.hpp"
#include "measure/health.hpp"
#include "output_observers.hpp"

namespace chute {

// ---- profiles, time series, regime (src/measure) ----
RegimeParams regime_params(const Scene& s) {
  RegimeParams p;
  p.window = s.num("regime.window");
  p.drift_tol = s.num("regime.drift_tol");
  p.ke_drift_tol = s.num("regime.ke_drift_tol");
  p.ke_arrest = s.num("regime.ke_arrest");
  p.arrest_time = s.num("regime.arrest_time");
  return p;
}

TrendParams trend_params(const Scene& s) {
  TrendParams p;
  p.window = s.num("regime.trend_window");
  p.block = s.num("regime.trend_block");
  p.horizon = s.num("regime.trend_horizon");
  p.tol = s.num("regime.trend_tol");
  p.z = s.num("regime.trend_z");
  p.max_window = s.num("regime.trend_window_max");
  return p;
}

ProfileOptions profile_options(const Scene& s, const ChuteConfig& cfg, std::int64_t interval) {
  ProfileOptions o;
  o.interval = interval;
  o.sampler.bins = DepthBins::make(s.num("profiles.bin_width"), s.num("profiles.below"));
  o.sampler.n_hist = static_cast<int>(s.integer("profiles.hist_bins"));
  o.sampler.z_max = s.num("profiles.z_max") > 0 ? s.num("profiles.z_max") : 2.0 * cfg.h_nominal + 20.0;
  o.blocks = static_cast<int>(s.integer("profiles.blocks"));
  o.block_samples = std::max<std::int64_t>(1, std::llround(s.num("profiles.block_time") / (interval * cfg.model.dt)));
  o.wait_steady = s.boolean("profiles.wait_steady");
  o.converge_tol = s.num("profiles.converge_tol");
  EstimatorContext& e = o.est;
  e.area = cfg.box.lx * cfg.box.ly;
  e.rho = cfg.density();
  e.theta_deg = s.num("flow.theta_deg");
  e.mu = cfg.model.mu;
  e.d = 1.0;
  e.h_nominal = cfg.h_nominal;
  e.smooth = s.num("profiles.smooth");
  e.bulk_lo = s.num("profiles.bulk_lo");
  e.bulk_hi = s.num("profiles.bulk_hi");
  if (e.bulk_lo >= e.bulk_hi)
    throw SceneError("profiles.bulk_lo", "value " + std::to_string(e.bulk_lo) +
                                             " must be below profiles.bulk_hi = " + std::to_string(e.bulk_hi));
  e.surface_fraction = s.num("profiles.surface_fraction");
  e.tmax_search = s.num("profiles.tmax_search");
  e.bagnold_nominal = s.str("profiles.bagnold_height") == "nominal";
  return o;
}

namespace {
std::int64_t steps_for(double time_units, double dt) {
  return std::max<std::int64_t>(1, std::llround(time_units / dt));
}
}  // namespace

std::vector<std::unique_ptr<Observer>> make_observers(const Scene& scene, const ChuteConfig& cfg,
                                                      const std::string& run_dir) {
  std::vector<std::unique_ptr<Observer>> obs;
  const double dt = cfg.model.dt;
  auto steps = [&](double t) { return steps_for(t, dt); };

  // ---- time series and profiles (src/measure): the series first, the profiles read it ----
  TimeSeriesOptions to;
  to.interval = steps(scene.num("timeseries.interval"));
  to.regime = regime_params(scene);
  to.trend = trend_params(scene);
  to.measured_block = scene.num("profiles.block_time");
  to.arrest_decay_window = scene.num("regime.arrest_decay_window");
  to.flow.min_time = scene.num("regime.flow_window");
  to.flow.flow_ke = scene.num("regime.flow_ke");
  to.flow.trend = to.trend;
  to.flow.trend.window = scene.num("regime.flow_window");
  to.flow.trend.tol = scene.num("regime.flow_tol");
  auto series = std::make_unique<TimeSeriesFileObserver>(to, run_dir);
  const TimeSeriesObserver* series_ptr = series.get();
  obs.push_back(std::move(series));
  if (scene.boolean("profiles.enabled")) {
    ProfileOptions po = profile_options(scene, cfg, steps(scene.num("profiles.interval")));
    obs.push_back(std::make_unique<ProfileFilesObserver>(po, series_ptr, run_dir));
  }

  // Health checks and the energy balance: always on (a record step every interval).
  HealthConfig hc;
  hc.interval = steps_for(scene.num("health.interval"), dt);
  hc.max_overlap = scene.num("health.max_overlap");
  hc.overlap_rule = scene.num("health.overlap_rule");
  hc.below_base = scene.num("health.below_base");
  hc.max_height = scene.num("health.max_height");
  obs.push_back(std::make_unique<HealthObserver>(hc));

  // ---- ParaView files and pictures (render/) ----
  if (scene.num("output.vtk_interval") > 0 && (scene.boolean("output.vtk_grains") || scene.boolean("output.vtk_contacts"))) {
    VtkOutputOptions o;
    o.interval = steps_for(scene.num("output.vtk_interval"), dt);
    o.grains = scene.boolean("output.vtk_grains");
    o.contacts = scene.boolean("output.vtk_contacts");
    o.compressor = parse_compressor(scene.str("output.vtk_compressor"));
    o.h_nominal = cfg.h_nominal;
    o.from = scene.num("output.vtk_from");
    o.until = scene.num("output.vtk_until");
    if (o.until > 0 && o.until < o.from)
      throw SceneError("output.vtk_until", "value " + std::to_string(o.until) + " is before output.vtk_from = " +
                                               std::to_string(o.from) + " (0 = until the end)");
    obs.push_back(std::make_unique<VtkOutputObserver>(run_dir, o));
  }
  if (scene.num("output.snapshot_interval") > 0) {
    SnapshotOptions o;
    o.interval = steps_for(scene.num("output.snapshot_interval"), dt);
    o.render.color = parse_color_by(scene.str("output.snapshot_color"));
    o.render.width = int(scene.integer("output.snapshot_width"));
    o.render.height = int(scene.integer("output.snapshot_height"));
    o.h_nominal = cfg.h_nominal;
    obs.push_back(std::make_unique<SnapshotObserver>(run_dir, o));  // fails here, before the run, without OpenGL
  }
  return obs;
}

JudgeSpec make_stage_judge(const std::vector<std::unique_ptr<Observer>>& observers, const Scene& scene) {
  const TimeSeriesObserver* ts = nullptr;
  const ProfileObserver* prof = nullptr;
  for (const auto& o : observers) {
    if (!ts) ts = dynamic_cast<const TimeSeriesObserver*>(o.get());
    if (!prof) prof = dynamic_cast<const ProfileObserver*>(o.get());
  }
  JudgeSpec j;
  j.check_interval = scene.num("timeseries.interval");
  j.judge = [ts, prof](const Stage& st, const Snapshot& s) -> std::string {
    const bool arrested = ts != nullptr && ts->arrested_now(s.time);
    switch (st.until) {
      case StageEnd::Arrested: return arrested ? "arrested" : "";
      case StageEnd::Steady: return ts != nullptr && ts->steady_now(s.time) ? "steady" : "";
      case StageEnd::Converged: return prof != nullptr && prof->converged() ? "converged" : "";
      case StageEnd::Relaxed:
        if (ts != nullptr && ts->arrested_for_good_now(s.time)) return "arrested";
        return ts != nullptr && ts->relaxed_now(s.time) ? "relaxed" : "";
      case StageEnd::Decided:
        if (ts != nullptr && ts->arrested_for_good_now(s.time)) return "arrested";
        return ts != nullptr && ts->sustained_now(s.time) ? "flowing" : "";
      case StageEnd::Measured:
        if (arrested) return "arrested";
        return prof != nullptr && prof->converged() ? "converged" : "";
      case StageEnd::Duration: return "";
    }
    return "";
  };
  return j;
}

void apply_convergence_ends(const Scene& scene, std::vector<Stage>& stages) {
  const double tol = scene.num("profiles.converge_tol");
  for (std::size_t i = 0; i < stages.size(); ++i) {
    Stage& st = stages[i];
    const bool converges = st.until == StageEnd::Converged || st.until == StageEnd::Measured;
    if (converges && !(tol > 0 && scene.boolean("profiles.enabled")))
      throw SceneError("stage[" + std::to_string(i) + "].until",
                       std::string("value \"") + to_string(st.until) +
                           "\" needs profiles.converge_tol > 0 and profiles.enabled = true");
    if (converges && !st.measure)
      throw SceneError("stage[" + std::to_string(i) + "].until",
                       std::string("value \"") + to_string(st.until) + "\" needs a measuring stage (stage[" + std::to_string(i) +
                           "].measure = true)");
    if (tol > 0 && st.measure && st.until == StageEnd::Duration) st.until = StageEnd::Converged;
  }
}

}  // namespace chute
