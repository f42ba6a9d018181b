#include "studies/sweep/sweep_plan.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "run/configure.hpp"
#include "studies/sweep/sweep_chain.hpp"
#include "io/scene.hpp"

namespace chute {

namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The run folder's scene is the point's scene: the same text, or (written by a binary whose
// schema had fewer keys) the same scene once read with today's schema, every key it lacks at
// its default. So adding a scene key does not make every finished run look changed.
bool same_scene_as(const fs::path& stored, const std::string& resolved) {
  if (read_text(stored) == resolved) return true;
  try {
    return Scene::from_file(stored.string(), {}).resolved_toml() == resolved;
  } catch (const std::exception&) {
    return false;
  }
}

PointParams params_of(const Scene& sc, const ChuteConfig& c) {
  PointParams p;
  p.h = c.h_nominal;
  p.theta_deg = c.stages.empty() ? sc.num("flow.theta_deg") : c.stages.back().theta_deg;
  p.mu = c.model.mu;
  p.k_n = c.model.k_n;
  p.e_n = c.model.e_n;
  p.dt = c.model.dt;
  p.n_c = c.model.dt > 0 ? c.t_contact / c.model.dt : 0;
  p.lx = c.box.lx;
  p.ly = c.box.ly;
  for (auto& st : c.stages) {
    p.t_total += st.duration;
    if (st.measure) p.t_measure += st.duration;
  }
  p.base_depth = c.base.depth;
  p.seed = static_cast<std::int64_t>(c.seed);
  p.n_flowing = c.flowing_count();
  return p;
}

}  // namespace

const char* to_string(PointAction a) {
  switch (a) {
    case PointAction::Skip: return "skip";
    case PointAction::Resume: return "resume";
    case PointAction::Run: return "run";
    case PointAction::Invalid: return "invalid";
  }
  return "?";
}

bool summary_complete(const std::string& run_dir, nlohmann::json* summary) {
  const fs::path p = fs::path(run_dir) / "summary.json";
  if (!fs::is_regular_file(p)) return false;
  try {
    nlohmann::json j = nlohmann::json::parse(read_text(p));
    const bool ok = j.is_object() && j.contains("steps") && !j.contains("error") &&
                    !(j.contains("interrupted") && j["interrupted"].get<bool>());
    if (ok && summary) *summary = std::move(j);
    return ok;
  } catch (const std::exception&) {
    return false;
  }
}

std::string latest_checkpoint(const std::string& run_dir) {
  const fs::path dir = fs::path(run_dir) / "checkpoints";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return "";
  std::string best;
  long long best_step = -1;
  for (auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("ckpt-", 0) != 0 || e.path().extension() != ".h5") continue;
    try {
      const long long step = std::stoll(n.substr(5));
      if (step > best_step) {
        best_step = step;
        best = e.path().string();
      }
    } catch (...) {
    }
  }
  return best;
}

PointPlan plan_point(const SweepSpec& s, std::size_t i, const std::string& out_dir, bool force, int threads_per_run,
                     const CostModel& cost) {
  const SweepPoint& pt = s.points[i];
  PointPlan pl;
  try {
    const Scene sc = Scene::from_file(s.base_scene, pt.sets);
    const ChuteConfig c = chute_config(sc);
    pl.resolved = sc.resolved_toml();
    pl.params = params_of(sc, c);
  } catch (const SceneError& e) {
    pl.action = PointAction::Invalid;
    pl.error = e.what();
    return pl;
  }
  const PointParams& p = pl.params;
  const double n = double(p.n_flowing) + cost.base_per_area_depth * p.base_depth * p.lx * p.ly;
  const double steps = p.dt > 0 ? p.t_total / p.dt : 0;
  const double rate = cost.rate * std::pow(p.k_n / cost.k_ref, cost.rate_exponent) * std::max(1, threads_per_run);
  pl.est_particle_steps = n * steps;
  pl.est_wall_s = pl.est_particle_steps / rate;

  const fs::path dir = fs::path(out_dir) / pt.name;
  const bool has_scene = fs::is_regular_file(dir / "scene.toml");
  const bool same_scene = has_scene && same_scene_as(dir / "scene.toml", pl.resolved);
  if (force) {
    pl.action = PointAction::Run;
    pl.note = "--force";
  } else if (same_scene && summary_complete(dir.string())) {
    pl.action = PointAction::Skip;
  } else if (has_scene && !same_scene) {
    pl.action = PointAction::Run;
    pl.note = "its scene changed since it ran; rerun from scratch";
  } else if (same_scene && !latest_checkpoint(dir.string()).empty()) {
    pl.action = PointAction::Resume;
    pl.note = "unfinished; continues " + fs::path(latest_checkpoint(dir.string())).filename().string();
  } else {
    pl.action = PointAction::Run;
    if (fs::exists(dir)) pl.note = "unfinished, no checkpoint; rerun from scratch";
  }
  return pl;
}

std::vector<PointPlan> plan_sweep(const SweepSpec& s, const std::string& out_dir, bool force, int threads_per_run,
                                  const CostModel& cost) {
  std::vector<PointPlan> plans;
  for (std::size_t i = 0; i < s.points.size(); ++i) plans.push_back(plan_point(s, i, out_dir, force, threads_per_run, cost));
  propagate_chain_reruns(s, plans);
  return plans;
}

}  // namespace chute
