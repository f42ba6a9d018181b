#include "studies/sweep/sweep_plots.hpp"

// render/ is a separate library (VTK); without it the sweep still writes its data.
#if __has_include("run_plots.hpp")
#define CHUTELAB_SWEEP_PLOTS 1
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>

#include "render_error.hpp"
#include "run_plots.hpp"
#include "studies/sweep/theta_stop_fit.hpp"
#include "style.hpp"
#endif

namespace chute {

#ifdef CHUTELAB_SWEEP_PLOTS
namespace {

namespace fs = std::filesystem;

// The summary.json entry that holds a varied scene key's value (parameter_figure's x).
std::string summary_parameter(const std::string& key) {
  if (key == "box.h") return "H_nominal";
  if (key == "contact.mu") return "mu";
  if (key == "contact.k_n") return "k_n";
  if (key == "contact.e_n") return "e_n";
  if (key == "flow.theta_deg" || (key.rfind("stage[", 0) == 0 && key.find("theta_deg") != std::string::npos))
    return "theta_deg";
  return key;
}

std::string short_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

double cell_number(const SweepTable& t, std::size_t row, const std::string& col) {
  const std::string v = t.cell(row, col);
  try {
    return v.empty() ? NAN : std::stod(v);
  } catch (...) {
    return NAN;
  }
}

Figure phase_diagram_figure(const nlohmann::json& fig, const std::vector<RunData>& runs, const SweepTable& ts) {
  Panel p;
  p.x_title = "θ (deg)";
  p.y_title = "H / d";
  p.legend = true;
  Curve flowing, arrested, undecided, stop;
  flowing.label = "steady / flowing";
  arrested.label = "no sustained flow";
  undecided.label = "undecided (run too short to tell)";
  undecided.colour = curve_colour(7);
  undecided.line = false;
  undecided.points = true;
  stop.label = "θ_stop(H)";
  flowing.colour = curve_colour(0);
  arrested.colour = curve_colour(1);
  stop.colour = {0, 0, 0};
  flowing.line = arrested.line = false;
  flowing.points = arrested.points = true;
  for (const auto& r : runs) {
    const double th = summary_number(r.summary, "theta_deg"), h = summary_number(r.summary, "H_nominal");
    const std::string f = flow_state(r.summary);
    Curve& c = f == "arrested" ? arrested : f == "undecided" ? undecided : flowing;
    if (f.empty() || !std::isfinite(th) || !std::isfinite(h)) continue;
    c.x.push_back(th);
    c.y.push_back(h);
  }
  for (std::size_t i = 0; i < ts.rows.size(); ++i) {
    stop.x.push_back(cell_number(ts, i, "theta_stop"));
    stop.y.push_back(cell_number(ts, i, "H"));
  }
  p.curves = {flowing, arrested, undecided, stop};
  // The fit of tan θ_stop(H) (a bisection's theta_stop_fit.json), as a line over the heights run.
  if (fig.contains("theta_stop_fit") && fig["theta_stop_fit"].contains("theta1_deg")) {
    const auto& j = fig["theta_stop_fit"];
    ThetaStopFit fit;
    fit.theta1 = j["theta1_deg"]["value"].get<double>();
    fit.theta2 = j["theta2_deg"]["value"].get<double>();
    fit.a = j["A_d"]["value"].get<double>();
    Curve c;
    c.label = "fit: θ1 = " + short_number(fit.theta1) + "°, θ2 = " + short_number(fit.theta2) + "°, A = " + short_number(fit.a) + " d";
    c.colour = curve_colour(2);
    double hmax = 0;
    for (double h : stop.y) hmax = std::max(hmax, std::isfinite(h) ? h : 0.0);
    for (double h = 1.0; h <= std::max(hmax, 10.0) * 1.1; h += 0.25) {
      c.x.push_back(fit.at(h));
      c.y.push_back(h);
    }
    p.curves.push_back(c);
  }
  Figure f;
  f.title = fig.value("title", "");
  f.panels = {p};
  f.width = 1200;
  f.height = 1000;
  return f;
}

Figure zeta_figure(const nlohmann::json& fig, const SweepTable& z) {
  Panel p;
  p.x_title = "μ";
  p.y_title = "ζ / ζ_max";
  p.legend = true;
  std::map<std::string, Curve> series;
  const std::string skey = z.columns.empty() ? "" : z.columns[0], xkey = z.columns.size() > 1 ? z.columns[1] : "";
  for (std::size_t i = 0; i < z.rows.size(); ++i) {
    Curve& c = series[z.cell(i, skey)];
    c.x.push_back(cell_number(z, i, xkey));
    c.y.push_back(cell_number(z, i, "zeta_over_max"));
  }
  std::size_t k = 0;
  for (auto& [label, c] : series) {
    c.label = skey + " = " + label;
    c.colour = curve_colour(k++);
    c.points = true;
    p.curves.push_back(c);
  }
  p.empty_note = "no ζ in these runs' summaries";
  Figure f;
  f.title = fig.value("title", "");
  f.panels = {p};
  f.width = 1200;
  f.height = 900;
  return f;
}

// Issue 10's panel: the paper infers the frictional dissipation from ζ = ⟨χ⟩⟨Z_c⟩ (times μ);
// the runs measure it. Left: measured dissipation by mechanism per unit base area, with the
// gravity power it must balance. Right: the shapes compared, each curve over its own maximum, so
// the reader sees whether μ⟨χ⟩⟨Z_c⟩ tracks the measured sliding dissipation; and the sliding share.
Figure dissipation_figure(const std::vector<RunData>& runs) {
  struct Row {
    double mu, slide, slide_err, normal, normal_err, gravity, proxy;
  };
  std::map<double, std::vector<Row>> by_theta;  // one series per angle
  for (const auto& r : runs) {
    const auto& s = r.summary;
    Row w{summary_number(s, "mu"),
          summary_number(s, "dissipation.sliding"),
          summary_number(s, "dissipation.errors.sliding"),
          summary_number(s, "dissipation.normal"),
          summary_number(s, "dissipation.errors.normal"),
          summary_number(s, "dissipation.gravity_power"),
          summary_number(s, "mu") * summary_number(s, "averages.chi") * summary_number(s, "averages.Zc")};
    if (!std::isfinite(w.mu)) continue;
    by_theta[summary_number(s, "theta_deg")].push_back(w);
  }
  Panel a, b;
  a.x_title = b.x_title = "μ";
  a.y_title = "power per unit base area (m g^1.5 d^-1.5)";
  b.y_title = "over its maximum / share";
  a.legend = b.legend = true;
  std::size_t k = 0;
  auto format_number = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return std::string(buf);
  };
  auto band = [](Curve& c, double y, double e) {
    c.lo.push_back(std::isfinite(e) ? y - e : y);
    c.hi.push_back(std::isfinite(e) ? y + e : y);
  };
  for (auto& [theta, rows] : by_theta) {
    std::sort(rows.begin(), rows.end(), [](const Row& x, const Row& y) { return x.mu < y.mu; });
    const std::string at = by_theta.size() > 1 ? " (θ = " + format_number(theta) + "°)" : "";
    Curve slide, normal, gravity, slide_n, proxy_n, share;
    double max_slide = 0, max_proxy = 0;
    for (const Row& w : rows) {
      max_slide = std::max(max_slide, std::isfinite(w.slide) ? w.slide : 0.0);
      max_proxy = std::max(max_proxy, std::isfinite(w.proxy) ? w.proxy : 0.0);
    }
    for (const Row& w : rows) {
      for (Curve* c : {&slide, &normal, &gravity, &slide_n, &proxy_n, &share}) c->x.push_back(w.mu);
      slide.y.push_back(w.slide);
      band(slide, w.slide, w.slide_err);
      normal.y.push_back(w.normal);
      band(normal, w.normal, w.normal_err);
      gravity.y.push_back(w.gravity);
      slide_n.y.push_back(max_slide > 0 ? w.slide / max_slide : NAN);
      proxy_n.y.push_back(max_proxy > 0 ? w.proxy / max_proxy : NAN);
      share.y.push_back(w.slide / (w.slide + w.normal));
    }
    slide.label = "Coulomb sliding" + at;
    normal.label = "normal damping" + at;
    gravity.label = "gravity power" + at;
    slide_n.label = "sliding dissipation / max" + at;
    proxy_n.label = "μ⟨χ⟩⟨Z_c⟩ / max" + at;
    share.label = "sliding share of dissipation" + at;
    for (Curve* c : {&slide, &normal, &gravity, &slide_n, &proxy_n, &share}) c->points = true;
    slide.colour = slide_n.colour = curve_colour(k);
    normal.colour = share.colour = curve_colour(k + 1);
    gravity.colour = proxy_n.colour = curve_colour(k + 2);
    gravity.line = false;
    share.lo.clear(), share.hi.clear();
    a.curves.insert(a.curves.end(), {slide, normal, gravity});
    b.curves.insert(b.curves.end(), {slide_n, proxy_n, share});
    k += 3;
  }
  a.empty_note = b.empty_note = "no dissipation in these runs' summaries";
  Figure f;
  f.title = "measured dissipation by mechanism against the paper's proxy μ⟨χ⟩⟨Z_c⟩";
  f.columns = 2;
  f.panels = {a, b};
  f.width = 1800;
  f.height = 800;
  return f;
}

}  // namespace
#endif

bool sweep_plots_available() {
#ifdef CHUTELAB_SWEEP_PLOTS
  return true;
#else
  return false;
#endif
}

std::vector<std::string> draw_sweep_plots(const SweepSpec& s, const nlohmann::json& fig, const SweepTable& theta_stop,
                                          const SweepTable& zeta, const std::string& out_dir,
                                          std::vector<std::string>* notes) {
  std::vector<std::string> written;
#ifdef CHUTELAB_SWEEP_PLOTS
  // The finished runs, and those of them the profile overlays show.
  std::vector<RunData> all, shown;
  std::vector<std::string> labels;
  for (const auto& r : fig["runs"]) {
    if (r.value("status", "") != "ok") continue;
    RunData d = load_run((fs::path(out_dir) / r.value("dir", "")).string());
    if (r.value("in_profile_overlay", false)) {
      shown.push_back(d);
      labels.push_back(r.value("label", ""));
    }
    all.push_back(std::move(d));
  }
  if (all.empty()) {
    if (notes) notes->push_back("no finished run to plot");
    return written;
  }
  fs::create_directories(fs::path(out_dir) / "plots");
  const std::string title = fig.value("title", "");
  auto draw = [&](Figure f, const std::string& name) {
    f.title = title + (f.title.empty() || f.title == title ? "" : "\n" + f.title);
    try {
      write_figure(f, (fs::path(out_dir) / "plots" / name).string());
      written.push_back("plots/" + name);
    } catch (const std::exception& e) {
      if (notes) notes->push_back(name + ": " + e.what());
    }
  };
  if (s.figure == SweepFigure::PhaseDiagram) {
    draw(phase_diagram_figure(fig, all, theta_stop), "phase_diagram.png");
    return written;
  }
  if (!shown.empty()) {
    draw(profile_overlay_figure(shown, labels), "profiles_overlay.png");
    if (s.plot.x == "box.h") {  // the paper's z/H collapse of the height sweep
      OverlayOptions o;
      o.z_over_h = true;
      draw(profile_overlay_figure(shown, labels, o), "profiles_overlay_z_over_H.png");
    }
  }
  if (!s.plot.x.empty()) {
    const std::vector<std::string> q = {"phi", "vx", "T", "Zc", "chi", "zeta", "summary.bagnold.A"};
    const std::vector<RunData>& runs = s.figure == SweepFigure::MuEffect && !shown.empty() ? shown : all;
    draw(parameter_figure(runs, summary_parameter(s.plot.x), q), "averages_vs_" + summary_parameter(s.plot.x) + ".png");
  }
  if (s.figure == SweepFigure::MuEffect) {
    draw(zeta_figure(fig, zeta), "zeta_over_max.png");
    draw(dissipation_figure(all), "dissipation_vs_mu.png");
  }
#else
  (void)s, (void)fig, (void)theta_stop, (void)zeta, (void)out_dir;
  if (notes) notes->push_back("plots not drawn: this build has no render/ library; figure.json and the tables hold their data");
#endif
  return written;
}

}  // namespace chute
