#include "classroom/demo_driver.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "run/install_paths.hpp"
#include "run/configure.hpp"
#include "classroom/demo_probe.hpp"
#include "classroom/demo_render.hpp"
#include "io/run_folder.hpp"
#include "io/scene.hpp"

namespace chute {

namespace fs = std::filesystem;

std::string default_demo_file() { return scenes_dir() + "/demo/mu_paradox.toml"; }

DemoRunFn default_demo_run() {
  return [](const RunArgs& a, nlohmann::json* s) { return run_scene(a, s); };
}

namespace {

double get(const nlohmann::json& j, const char* k, double def = NAN) {
  return j.is_object() && j.contains(k) && j[k].is_number() ? j[k].get<double>() : def;
}

Measured measured(const nlohmann::json& s, const char* k) {
  const nlohmann::json none;
  return {get(s.value("averages", none), k), get(s.value("averages_err", none), k)};
}

std::string mu_text(double mu) {
  std::ostringstream o;
  o << mu;
  return o.str();
}

std::string percent(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f %%", 100 * x);
  return b;
}

}  // namespace

DemoPoint point_from_summary(double mu, const nlohmann::json& run) {
  // The profile module's depth averages; a demo-probe folder without them offers the sampler's.
  const bool own = !run.contains("averages") && run.contains("demo_sampler");
  const nlohmann::json& s = own ? run["demo_sampler"] : run;
  DemoPoint p;
  p.mu = mu;
  p.vx = measured(s, "vx");
  p.T = measured(s, "T");
  p.Zc = measured(s, "Zc");
  p.chi = measured(s, "chi");
  p.zeta = measured(s, "zeta");
  p.phi = measured(s, "phi");
  p.has_phi = std::isfinite(p.phi.v);
  // The drift the notes quote is the relative change between the halves of the window: the
  // sampler's averages_drift, or the regime check's. (The profile module's averages_drift is a
  // slope per unit time, docs/measurements.md "Drift": not the same quantity.)
  if (own && s.contains("averages_drift")) {
    p.drift_vx = get(s["averages_drift"], "vx", 0.0);
    p.drift_T = get(s["averages_drift"], "T", 0.0);
  } else if (run.contains("regime_detail")) {
    p.drift_vx = get(run["regime_detail"], "drift_vx", 0.0);  // between the window's halves
  }
  p.averages_source = own ? "demo sampler" : "profile module";
  if (s.contains("averaging_window"))
    p.t_window = get(s["averaging_window"], "t_end", 0.0) - get(s["averaging_window"], "t_start", 0.0);
  // Dissipation by mechanism: the profile module's exact rates over the averaging window (from
  // the engine's energy tallies), else its binned ones, else the demo sampler's tallies.
  if (s.contains("dissipation") && s["dissipation"].is_object()) {
    const auto& d0 = s["dissipation"];
    const bool exact = d0.contains("exact") && std::isfinite(get(d0["exact"], "sliding"));
    const auto& d = exact ? d0["exact"] : d0;
    const double sl = get(d, "sliding"), no = get(d, "normal"), ta = get(d, "tangential", 0.0);
    if (std::isfinite(sl) && std::isfinite(no) && sl + no + ta > 0) {
      p.has_dissipation = true;
      p.sliding_share = sl / (sl + no + ta);
      p.normal_share = no / (sl + no + ta);
      p.dissipation_source = exact ? "profile module, exact (energy tallies over the window)" : "profile module, binned";
    }
  }
  if (!p.has_dissipation && s.contains("dissipation_window")) {
    const auto& d = s["dissipation_window"];
    if (get(d, "sliding", 0.0) + get(d, "normal", 0.0) > 0) {
      p.has_dissipation = true;
      p.sliding_share = get(d, "sliding_share", 0.0);
      p.normal_share = get(d, "normal_share", 0.0);
      p.dissipation_source = "engine energy tallies over the averaging window";
    }
  }
  if (run.contains("regime") && run["regime"].is_string()) p.regime = run["regime"].get<std::string>();
  p.wall_s = get(run, "wall_s", 0.0);
  p.cpu_s = get(run, "cpu_s", 0.0);
  return p;
}

DemoTrend trend(const std::vector<DemoPoint>& pts, Measured DemoPoint::*q) {
  DemoTrend t;
  if (pts.empty()) return t;
  for (std::size_t i = 1; i < pts.size(); ++i)
    if ((pts[i].*q).v < (pts[t.i_min].*q).v) t.i_min = i;
  const Measured m = pts[t.i_min].*q;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i == t.i_min) continue;
    const Measured o = pts[i].*q;
    const double gap = o.v - m.v, bars = o.err + m.err;
    const double z = gap / std::max(1e-300, std::hypot(o.err, m.err));
    const bool beyond = std::isfinite(bars) && gap > bars;
    if (i < t.i_min) {
      t.falls = t.falls || beyond;
      t.z_fall = std::max(t.z_fall, z);
    } else {
      t.rises = t.rises || beyond;
      t.z_rise = std::max(t.z_rise, z);
    }
  }
  return t;
}

std::string fmt_value(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  char b[32];
  const int mag = v == 0 ? 0 : int(std::floor(std::log10(std::fabs(v))));
  const int dec = std::max(0, digits - 1 - mag);
  std::snprintf(b, sizeof b, "%.*f", dec, v);
  return b;
}

std::string fmt_measured(const Measured& m) {
  if (!std::isfinite(m.err) || m.err <= 0) return fmt_value(m.v);
  // Two significant digits of the error, the value to the same decimal place.
  const int dec = std::max(0, 1 - int(std::floor(std::log10(m.err))));
  char b[64];
  std::snprintf(b, sizeof b, "%.*f ± %.*f", dec, m.v, dec, m.err);
  return b;
}

std::string demo_table_markdown(const std::vector<DemoPoint>& pts) {
  std::ostringstream o;
  o << "| μ | ⟨V_x⟩ (√(gd)) | ⟨T⟩ (gd) | ⟨Z_c⟩ | ⟨χ⟩ | ζ = ⟨χ⟩⟨Z_c⟩ | dissipated by sliding / normal damping | drift of ⟨V_x⟩ | regime | wall s |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& p : pts) {
    char drift[32];
    std::snprintf(drift, sizeof drift, "%+.1f %%", 100 * p.drift_vx);
    o << "| " << mu_text(p.mu) << " | " << fmt_measured(p.vx) << " | " << fmt_measured(p.T) << " | "
      << fmt_measured(p.Zc) << " | " << fmt_measured(p.chi) << " | " << fmt_measured(p.zeta) << " | "
      << (p.has_dissipation ? percent(p.sliding_share) + " / " + percent(p.normal_share) : "n/a") << " | " << drift << " | "
      << (p.regime.empty() ? "?" : p.regime) << " | " << fmt_value(p.wall_s, 3) << " |\n";
  }
  return o.str();
}

std::string demo_headline(const std::vector<DemoPoint>& pts) {
  std::vector<DemoPoint> ok;
  for (const auto& p : pts)
    if (p.rc == 0 && std::isfinite(p.vx.v)) ok.push_back(p);
  if (ok.size() < 2) return "Too few runs finished to compare";
  const DemoTrend tv = trend(ok, &DemoPoint::vx), tt = trend(ok, &DemoPoint::T);
  const std::string beyond_v = " beyond μ ≈ " + mu_text(ok[tv.i_min].mu), beyond_t = " beyond μ ≈ " + mu_text(ok[tt.i_min].mu);
  if (tv.non_monotonic() && tt.non_monotonic())
    return "More grain friction, yet a faster and hotter flow" + beyond_v;
  if (tv.non_monotonic()) return "More grain friction, yet a faster flow" + beyond_v;
  if (tt.non_monotonic()) return "More grain friction: a slower flow, but a hotter one" + beyond_t;
  if (tv.falls) return "More grain friction, a slower flow";
  if (tv.rises) return "More grain friction, a faster flow";
  return "Grain friction and the flow: no change beyond the error bars";
}

std::string demo_summary_text(const DemoSpec& spec, const nlohmann::json& flow, const std::vector<DemoPoint>& pts) {
  std::ostringstream o;
  o << "== " << spec.title << " ==\n" << demo_headline(pts) << ".\n";
  if (flow.is_object()) {
    char b[256];
    std::snprintf(b, sizeof b, "θ = %s°, H = %s d, base %s × %s d, k_n = %s mg/d (the paper: 5.6e6), %s time units averaged per run\n",
                  fmt_value(get(flow, "theta_deg"), 3).c_str(), fmt_value(get(flow, "H_nominal"), 3).c_str(),
                  fmt_value(get(flow["box"], "lx"), 3).c_str(), fmt_value(get(flow["box"], "ly"), 3).c_str(),
                  fmt_value(get(flow, "k_n"), 2).c_str(), pts.empty() ? "?" : fmt_value(pts.front().t_window, 3).c_str());
    o << b;
  }
  o << "\n" << demo_table_markdown(pts) << "\n";
  std::vector<DemoPoint> ok;
  for (const auto& p : pts)
    if (p.rc == 0 && std::isfinite(p.vx.v)) ok.push_back(p);
  if (ok.size() < 2) {
    o << "Too few runs finished to compare (" << ok.size() << " of " << pts.size() << ").\n";
    return o.str();
  }
  const DemoPoint &lo = ok.front(), &hi = ok.back();
  o << "What the class should see:\n";
  // Sliding contacts.
  bool chi_falls = true;
  for (std::size_t i = 1; i < ok.size(); ++i) chi_falls = chi_falls && ok[i].chi.v < ok[i - 1].chi.v;
  if (chi_falls)
    o << "  * Higher μ: fewer sliding contacts. The sliding fraction χ falls from " << fmt_value(lo.chi.v, 2)
      << " at μ = " << mu_text(lo.mu) << " to " << fmt_value(hi.chi.v, 2) << " at μ = " << mu_text(hi.mu) << ".\n";
  else {
    o << "  * The sliding fraction χ does not fall steadily in this run:";
    for (const auto& p : ok) o << " " << fmt_value(p.chi.v, 2) << " (μ = " << mu_text(p.mu) << ")";
    o << ".\n";
  }
  // Speed and agitation.
  auto describe = [&](Measured DemoPoint::*q, const char* what, const char* sym, const char* slow, const char* fast) {
    const DemoTrend t = trend(ok, q);
    const DemoPoint& m = ok[t.i_min];
    const DemoPoint* top = nullptr;  // the highest value above the minimum's μ
    for (std::size_t i = t.i_min + 1; i < ok.size(); ++i)
      if (!top || (ok[i].*q).v > (top->*q).v) top = &ok[i];
    const std::string at_lo = fmt_value((lo.*q).v), at_m = fmt_value((m.*q).v);
    if (t.non_monotonic()) {
      o << "  * The " << what << " " << slow << " until μ ≈ " << mu_text(m.mu) << " (" << sym << " from " << at_lo
        << " at μ = " << mu_text(lo.mu) << " to " << at_m << "), then " << fast << ": " << sym << " = "
        << fmt_value((top->*q).v) << " at μ = " << mu_text(top->mu);
      if ((top->*q).v > (lo.*q).v) o << ", more than at μ = " << mu_text(lo.mu);
      o << ".\n";
    } else if (t.rises) {
      o << "  * The " << what << " " << fast << " beyond μ ≈ " << mu_text(m.mu) << " (" << sym << " from " << at_m
        << " to " << fmt_value((top->*q).v) << " at μ = " << mu_text(top->mu) << ")";
      if (t.i_min > 0) o << "; below μ ≈ " << mu_text(m.mu) << " the change is within the error bars";
      o << ".\n";
    } else if (t.falls) {
      o << "  * The " << what << " " << slow << " as μ grows (" << sym << " from " << at_lo << " to " << at_m
        << " at μ = " << mu_text(m.mu) << "); in this run it does not rise again beyond the error bars.\n";
    } else {
      o << "  * The " << what << " (" << sym << ") does not change beyond the error bars in this run.\n";
    }
    return t;
  };
  const DemoTrend tv = describe(&DemoPoint::vx, "flow", "⟨V_x⟩", "slows down", "speeds up");
  const DemoTrend tt = describe(&DemoPoint::T, "agitation", "⟨T⟩", "falls", "rises");
  // ζ: the competition of "more friction per slide" and "fewer slides".
  std::size_t iz = 0;
  for (std::size_t i = 1; i < ok.size(); ++i)
    if (ok[i].zeta.v > ok[iz].zeta.v) iz = i;
  o << "  * ζ = χ Z_c (how much of the contact network slides) is largest at μ = " << mu_text(ok[iz].mu) << " ("
    << fmt_value(ok[iz].zeta.v, 2) << ")";
  if (iz + 1 < ok.size())
    o << " and " << fmt_value(hi.zeta.v, 2) << " at μ = " << mu_text(hi.mu) << ": more friction per slide, but fewer slides.\n";
  else
    o << ": here the network slides more as μ grows.\n";
  if (lo.has_dissipation && hi.has_dissipation)
    o << "  * Energy: at μ = " << mu_text(hi.mu) << ", sliding contacts dissipate " << percent(hi.sliding_share)
      << " of the energy, against " << percent(lo.sliding_share) << " at μ = " << mu_text(lo.mu)
      << "; normal damping (inelastic collisions) " << percent(hi.normal_share) << " and " << percent(lo.normal_share) << ".\n";
  o << (tv.non_monotonic() && tt.non_monotonic() ? "The μ paradox shows: more grain friction, and yet a faster, hotter flow beyond μ ≈ "
                                                       + mu_text(ok[tv.i_min].mu) + ".\n"
        : tv.non_monotonic() ? "The paradox shows in part: the flow speeds up again beyond μ ≈ " + mu_text(ok[tv.i_min].mu) +
                                   ", but the agitation does not rise again beyond its error bars.\n"
        : tt.non_monotonic() ? "The paradox shows in part: the agitation rises again beyond μ ≈ " + mu_text(ok[tt.i_min].mu) +
                                   ", but the speed does not beyond its error bars.\n"
                               : "The paradox did not show beyond the error bars in this run.\n");
  for (const auto& p : ok)
    if ((!p.regime.empty() && p.regime != "steady") || std::fabs(p.drift_vx) > 0.05)
      o << "  (note: at μ = " << mu_text(p.mu) << " the flow was " << (p.regime.empty() ? "not steady" : p.regime)
        << ": ⟨V_x⟩ changed by " << percent(p.drift_vx) << " between the halves of the averaging window)\n";
  for (const auto& p : pts)
    if (p.rc != 0) o << "  (the run at μ = " << mu_text(p.mu) << " failed with exit code " << p.rc << "; see " << p.dir << ")\n";
  return o.str();
}

namespace {

using Say = std::function<void(const std::string&)>;

// The demo file read and every panel's scene validated before anything runs.
struct DemoPlan {
  std::string file, dir;
  DemoSpec spec;
  std::vector<std::vector<std::string>> sets;  // each μ's scene overrides
  std::vector<double> durations;               // simulated time of each μ's protocol
  int parallel = 1;                            // runs at a time
};

// Reads the demo file, makes the demo folder and validates every panel's scene (bad input:
// SceneError or RunFolderError, nothing lost).
DemoPlan plan_demo(const DemoArgs& a) {
  DemoPlan p;
  p.file = a.file.empty() ? default_demo_file() : a.file;
  p.dir = a.out.empty() ? "runs/demo" : a.out;
  p.spec = read_demo_file(p.file);
  prepare_run_folder(p.dir, a.force);
  write_text_atomic(p.dir + "/flow.toml", p.spec.scene_toml);
  double shortest_run = INFINITY;  // simulated time of the shortest protocol
  for (double mu : p.spec.mu) {
    std::vector<std::string> s = p.spec.sets_for(mu);
    s.insert(s.end(), a.sets.begin(), a.sets.end());
    Scene sc = Scene::from_file(p.dir + "/flow.toml", s);
    const ChuteConfig cfg = chute_config(sc);
    double total = 0;
    for (const auto& st : cfg.stages) total += st.duration;
    shortest_run = std::min(shortest_run, total);
    p.durations.push_back(total);
    p.sets.push_back(s);
  }
  const auto extra = a.render ? demo_render_sets(p.spec, shortest_run) : std::vector<std::string>{};
  for (auto& s : p.sets) s.insert(s.end(), extra.begin(), extra.end());
  p.parallel = std::max(1, std::min<int>(a.parallel > 0 ? a.parallel : p.spec.parallel, int(p.spec.mu.size())));
  return p;
}

// One panel's run, its numbers read from its summary.json.
DemoPoint run_panel(const DemoPlan& p, const DemoArgs& a, const DemoRunFn& run, std::size_t i) {
  RunArgs ra;
  ra.scene = p.dir + "/flow.toml";
  ra.sets = p.sets[i];
  ra.out = p.dir + "/" + mu_label(p.spec.mu[i]);
  ra.threads = p.spec.threads_per_run;
  ra.force = a.force;
  ra.quiet = true;
  nlohmann::json s;
  const double cpu0 = thread_cpu_seconds();  // one OpenMP thread runs on this thread
  const int rc = run(ra, &s);
  const double cpu = thread_cpu_seconds() - cpu0;
  DemoPoint pt = point_from_summary(p.spec.mu[i], s);
  if (pt.cpu_s == 0 && p.spec.threads_per_run == 1) pt.cpu_s = cpu;
  pt.rc = rc;
  pt.dir = ra.out;
  return pt;
}

std::string finished_line(const DemoPoint& p) {
  if (p.rc == 0)
    return "  μ = " + mu_text(p.mu) + " done in " + fmt_value(p.wall_s, 3) + " s: ⟨V_x⟩ = " + fmt_measured(p.vx) +
           ", ⟨T⟩ = " + fmt_measured(p.T) + ", ⟨χ⟩ = " + fmt_measured(p.chi);
  return "  μ = " + mu_text(p.mu) + " failed (exit code " + std::to_string(p.rc) + "), see " + p.dir;
}

// Every panel, `parallel` at a time, longest first (with runs of unequal length the cores then
// finish together); a progress line every progress_interval wall seconds. In the demo file's order.
std::vector<DemoPoint> run_panels(const DemoPlan& p, const DemoArgs& a, const DemoRunFn& run, const Say& say,
                                  std::chrono::steady_clock::time_point t0) {
  const std::size_t n = p.spec.mu.size();
  std::vector<DemoPoint> pts(n);
  std::vector<int> state(n, 0);  // 0 waiting, 1 running, 2 done
  std::mutex mx;
  std::condition_variable cv;
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return p.durations[x] > p.durations[y]; });
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < order.size();) {
      const std::size_t i = order[k];
      { std::lock_guard<std::mutex> l(mx); state[i] = 1; }
      const DemoPoint pt = run_panel(p, a, run, i);
      std::lock_guard<std::mutex> l(mx);
      pts[i] = pt;
      state[i] = 2;
      say(finished_line(pt));
      cv.notify_all();
    }
  };
  std::vector<std::thread> pool;
  for (int k = 0; k < p.parallel; ++k) pool.emplace_back(worker);
  {
    std::unique_lock<std::mutex> l(mx);
    while (!std::all_of(state.begin(), state.end(), [](int s) { return s == 2; })) {
      if (cv.wait_for(l, std::chrono::duration<double>(a.progress_interval)) == std::cv_status::timeout) {
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::string s = "  [" + fmt_value(el, 3) + " s] running:";
        for (std::size_t i = 0; i < n; ++i)
          if (state[i] == 1) s += " μ = " + mu_text(p.spec.mu[i]);
        s += ", done " + std::to_string(std::count(state.begin(), state.end(), 2)) + " of " + std::to_string(n);
        l.unlock();
        say(s);
        l.lock();
      }
    }
  }
  for (auto& t : pool) t.join();
  return pts;
}

// The first finished run's summary.json: the flow's parameters for the summary's second line.
nlohmann::json flow_of(const std::vector<DemoPoint>& by_mu) {
  for (const auto& p : by_mu) {
    std::ifstream f(p.dir + "/summary.json");
    if (p.rc == 0 && f) return nlohmann::json::parse(f, nullptr, false);
  }
  return {};
}

// demo.json: every panel's numbers and the verdict on the two trends (wall_s added at the end).
nlohmann::json demo_json(const std::string& file, const DemoSpec& spec, const std::vector<DemoPoint>& by_mu) {
  nlohmann::json dj;
  dj["demo_file"] = file;
  dj["title"] = spec.title;
  auto arr = nlohmann::json::array();
  for (const auto& p : by_mu) {
    auto m = [](const Measured& x) { return nlohmann::json{{"value", x.v}, {"err", x.err}}; };
    arr.push_back({{"mu", p.mu}, {"dir", p.dir}, {"rc", p.rc}, {"vx", m(p.vx)}, {"T", m(p.T)}, {"Zc", m(p.Zc)},
                   {"chi", m(p.chi)}, {"zeta", m(p.zeta)}, {"drift_vx", p.drift_vx}, {"drift_T", p.drift_T},
                   {"sliding_share", p.has_dissipation ? nlohmann::json(p.sliding_share) : nlohmann::json(nullptr)},
                   {"normal_share", p.has_dissipation ? nlohmann::json(p.normal_share) : nlohmann::json(nullptr)},
                   {"averages_source", p.averages_source}, {"dissipation_source", p.dissipation_source},
                   {"wall_s", p.wall_s}, {"cpu_s", p.cpu_s}});
  }
  dj["runs"] = arr;
  const DemoTrend tv = trend(by_mu, &DemoPoint::vx), tt = trend(by_mu, &DemoPoint::T);
  dj["verdict"] = {{"vx_non_monotonic", tv.non_monotonic()}, {"vx_rises_after_min", tv.rises},
                   {"vx_mu_min", by_mu.empty() ? 0.0 : by_mu[tv.i_min].mu}, {"vx_z_fall", tv.z_fall},
                   {"vx_z_rise", tv.z_rise}, {"T_non_monotonic", tt.non_monotonic()}, {"T_rises_after_min", tt.rises},
                   {"T_mu_min", by_mu.empty() ? 0.0 : by_mu[tt.i_min].mu}, {"T_z_fall", tt.z_fall}, {"T_z_rise", tt.z_rise}};
  return dj;
}

// The pictures (when asked), then demo.json, table.md and summary.txt; their paths in res.files.
void write_demo_files(const DemoPlan& p, const DemoArgs& a, nlohmann::json dj, DemoResult& res,
                      std::chrono::steady_clock::time_point t0) {
  if (a.render) {
    const DemoRenderResult r = render_demo(p.spec, p.dir, res.points);
    res.files = r.files;
    if (!r.note.empty()) res.summary += "(" + r.note + ")\n";
  }
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  dj["wall_s"] = res.wall_s;
  res.summary += "Demo wall time: " + fmt_value(res.wall_s, 3) + " s. Files in " + p.dir + "/\n";
  write_text_atomic(p.dir + "/demo.json", dj.dump(2) + "\n");
  write_text_atomic(p.dir + "/table.md", demo_table_markdown(res.points));
  write_text_atomic(p.dir + "/summary.txt", res.summary);
  for (const char* f : {"demo.json", "table.md", "summary.txt"}) res.files.push_back(p.dir + "/" + f);
}

}  // namespace

int run_demo(const DemoArgs& a, DemoResult* result, DemoRunFn run) {
  const auto t0 = std::chrono::steady_clock::now();
  DemoPlan plan;
  try {
    plan = plan_demo(a);
  } catch (const SceneError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const RunFolderError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  const Say say = [&](const std::string& m) {
    if (!a.quiet) {
      std::printf("%s\n", m.c_str());
      std::fflush(stdout);
    }
  };
  // Pour (or load) the shared base once, before the runs share it (two runs pouring at once
  // would write the same cache file). One run's threads: several OpenMP threads on a tiny
  // pour only spin when the machine is shared.
  try {
    Scene sc = Scene::from_file(plan.dir + "/flow.toml", plan.sets.front());
    prepare_initial_state(sc, chute_config(sc), plan.spec.threads_per_run, say);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  std::string mus;
  for (double m : plan.spec.mu) mus += " " + mu_text(m);
  say("demo: " + std::to_string(plan.spec.mu.size()) + " runs (μ =" + mus + "), " + std::to_string(plan.parallel) +
      " at a time, " + std::to_string(plan.spec.threads_per_run) + " thread(s) each -> " + plan.dir);

  DemoResult res;
  res.points = run_panels(plan, a, run, say, t0);
  std::sort(res.points.begin(), res.points.end(), [](const DemoPoint& x, const DemoPoint& y) { return x.mu < y.mu; });
  res.summary = demo_summary_text(plan.spec, flow_of(res.points), res.points);
  try {
    write_demo_files(plan, a, demo_json(plan.file, plan.spec, res.points), res, t0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  if (!a.quiet) {
    std::printf("\n%s", res.summary.c_str());
    std::fflush(stdout);
  }
  const bool failed = std::any_of(res.points.begin(), res.points.end(), [](const DemoPoint& p) { return p.rc != 0; });
  if (result) *result = std::move(res);
  return failed ? 1 : 0;
}

}  // namespace chute
