#include "run/preflight.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "io/output_file.hpp"
#include "io/run_folder.hpp"
#include "io/state_file.hpp"
#include "model/number_text.hpp"
#include "run/exit_codes.hpp"
#include "run/observers.hpp"

namespace chute {

namespace fs = std::filesystem;

std::uint64_t output_estimate(const Scene& s, const ChuteConfig& c) {
  const double grains = (c.h_nominal + 0.6 * (c.base.depth + c.d_max) * c.density()) * c.box.lx * c.box.ly;
  const double per_state = 350.0 * grains + 65536.0;  // ~ bytes per grain in a state file
  return static_cast<std::uint64_t>(per_state * double(s.integer("checkpoint.keep") + 2));
}

void check_semantics(const Scene& s, const ChuteConfig& c, bool has_initial_state, std::vector<std::string>* warnings) {
  const double lo = s.num("profiles.bulk_lo"), hi = s.num("profiles.bulk_hi");
  if (lo >= hi)
    throw SceneError("profiles.bulk_lo", "value " + number_text(lo) + " is not below profiles.bulk_hi = " +
                                             number_text(hi) + ": the bulk window would be empty; allowed: bulk_lo < bulk_hi");
  if (c.h_nominal <= 0 && !has_initial_state)
    throw SceneError("box.h", "value " + number_text(c.h_nominal) +
                                  " gives no flowing grains (and no initial_state brings any); allowed: box.h > 0");
  const double z_max = s.num("profiles.z_max");
  if (s.boolean("profiles.enabled") && z_max > 0 && z_max <= c.h_nominal)
    throw SceneError("profiles.z_max", "value " + number_text(z_max) + " d is not above the flow's top (box.h = " +
                                           number_text(c.h_nominal) +
                                           " d): the profiles would cut the flow off; allowed: 0 (2 box.h + 20) or > " +
                                           number_text(c.h_nominal));
  bool measures = false;
  for (const auto& st : c.stages) measures = measures || (st.measure && st.duration > 0);
  if (!measures && s.boolean("profiles.enabled")) {
    const std::string why = s.stage_count() > 0 ? "none of the scene's [[stage]] blocks measures (measure = true with a duration)"
                                                : "protocol.measure_duration is 0";
    if (s.is_set("profiles.enabled"))
      throw SceneError("profiles.enabled", "value true, but " + why +
                                               ", so nothing would be measured; allowed: a measuring stage, or "
                                               "profiles.enabled = false");
    warnings->push_back(why + ": profiles.h5 and profiles.csv will hold no samples (only the flow's verdict is "
                              "kept)");
  }
}

namespace {
void count_grains(RunPlan& p) {
  if (p.init) {
    p.n_flowing = p.init->n_flowing;
    p.n_base = p.init->n_base;
    p.base_note = "from " + p.init->base_source;
    if (p.cfg.h_nominal > 0 && p.init->n_flowing != p.cfg.flowing_count())
      p.warnings.push_back("initial_state brings " + std::to_string(p.init->n_flowing) +
                           " flowing grains, not the " + std::to_string(p.cfg.flowing_count()) + " box.h = " +
                           number_text(p.cfg.h_nominal) + " gives: the run has the file's");
    return;
  }
  p.n_flowing = p.cfg.flowing_count();
  const std::string cache = base_cache_file(p.scene, p.cfg);
  std::error_code ec;
  if (p.scene.boolean("base.cache") && fs::exists(cache, ec) && cache_key_matches(cache, base_recipe(p.cfg))) {
    try {
      p.n_base = read_grains(cache).size();
      p.base_note = "cached in " + cache;
      return;
    } catch (const std::exception&) {  // unreadable: the run pours it again
    }
  }
  const ChuteConfig& c = p.cfg;
  p.n_base = static_cast<std::size_t>(0.6 * (c.base.depth + c.d_max) * c.density() * c.box.lx * c.box.ly);
  p.n_base_estimated = true;
  p.base_note = "poured at the start of the run";
}
}  // namespace

RunPlan plan_run(const RunArgs& a, const RunOptions& o) {
  if (a.scene.empty()) throw SceneError("", "a scene file is required (or --resume RUN_DIR)");
  RunPlan p;
  p.scene = Scene::from_file(a.scene, a.sets);
  p.cfg = chute_config(p.scene);
  apply_convergence_ends(p.scene, p.cfg.stages);
  check_input_files(p.scene);
  p.init = load_initial_state_file(p.scene, p.cfg);
  check_semantics(p.scene, p.cfg, p.init != nullptr, &p.warnings);
  p.dir = a.out.empty() ? o.default_prefix + p.scene.name() : a.out;
  p.output_bytes = output_estimate(p.scene, p.cfg);
  if (o.folder) check_run_folder(p.dir, a.force, p.output_bytes);
  p.threads = resolve_threads(a.threads);
  count_grains(p);
  return p;
}

int check_run(const RunArgs& a) {
  try {
    const RunPlan p = plan_run(a, RunOptions{});
    const ChuteConfig& c = p.cfg;
    std::printf("%s: valid; the run would write %s\n", a.scene.c_str(), p.dir.c_str());
    std::printf("  box %s x %s d, H = %s d -> %zu flowing grains + %s%zu base grains (%s)\n",
                number_text(c.box.lx).c_str(), number_text(c.box.ly).c_str(), number_text(c.h_nominal).c_str(),
                p.n_flowing, p.n_base_estimated ? "about " : "", p.n_base, p.base_note.c_str());
    std::printf("  k_n = %.4g, k_t = %.4g, e_n = %.3g (%s damping), mu = %.3g\n", c.model.k_n, c.model.k_t,
                c.model.e_n, to_string(c.model.damping), c.model.mu);
    std::printf("  t_c = %.4g, dt = %.4g (t_c / %.1f), %d thread(s)\n", c.t_contact, c.model.dt,
                c.t_contact / c.model.dt, p.threads);
    for (auto& st : c.stages)
      std::printf("  stage %-10s theta = %5.2f deg  %8.2f time units%s%s\n", st.name.c_str(), st.theta_deg,
                  st.duration, st.measure ? "  (measured)" : "",
                  st.until != StageEnd::Duration ? (std::string("  until ") + to_string(st.until)).c_str() : "");
    std::printf("  output: at most about %.3g MB (final state and checkpoints)\n", double(p.output_bytes) / 1e6);
    for (const auto& w : p.warnings) std::printf("  warning: %s\n", w.c_str());
    return 0;
  } catch (...) {
    return report_failure(std::current_exception());
  }
}

}  // namespace chute
