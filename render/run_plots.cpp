#include "run_plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numeric>

#include "measure/settled_state.hpp"
#include "render_error.hpp"

namespace chute {

namespace {

std::string fmt(double v, const char* f = "%.4g") {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

double first_height(const RunData& r, std::initializer_list<const char*> keys) {
  for (const char* k : keys) {
    const double h = summary_number(r.summary, k);
    if (std::isfinite(h) && h > 0) return h;
  }
  return NAN;
}
// H of depth averages and z/H: measured, else nominal (as the measurement's own averages).
double run_height(const RunData& r) { return first_height(r, {"H_measured", "H_nominal"}); }
// H of the Bagnold line: the one the fit used, else as above.
double bagnold_height(const RunData& r) { return first_height(r, {"bagnold.H", "H_measured", "H_nominal"}); }

std::string run_title(const RunData& r) {
  std::string t = r.summary.contains("scene") && r.summary["scene"].is_string() ? r.summary["scene"].get<std::string>() : r.name;
  std::string p;
  auto add = [&](const char* key, const std::string& label, const char* unit) {
    const double v = summary_number(r.summary, key);
    if (std::isfinite(v)) p += (p.empty() ? "" : "    ") + label + " = " + fmt(v) + unit;
  };
  add("theta_deg", "θ", "°");
  add("mu", "μ", "");
  if (const double k = summary_number(r.summary, "k_n"); std::isfinite(k)) p += (p.empty() ? "" : "    ") + std::string("k_n = ") + pretty_number(k) + " mg/d";
  add("H_nominal", "H", " d");
  add("H_measured", "H_measured", " d");
  return p.empty() ? t : t + "\n" + p;
}

Curve column_curve(const Columns& c, const std::string& xname, const std::string& yname, Rgb colour,
                   bool with_band) {
  Curve k;
  k.colour = colour;
  const auto* x = c.get(xname);
  const auto* y = c.get(yname);
  if (!x || !y) return k;
  k.x = *x;
  k.y = *y;
  if (with_band) {
    if (const auto* e = c.get(yname + "_err")) {
      k.lo.resize(k.y.size());
      k.hi.resize(k.y.size());
      for (std::size_t i = 0; i < k.y.size(); ++i) {
        k.lo[i] = k.y[i] - (*e)[i];
        k.hi[i] = k.y[i] + (*e)[i];
      }
    }
  }
  return k;
}

Panel profile_panel(const std::string& col, const std::string& ztitle) {
  Panel p;
  p.x_title = ztitle;
  p.y_title = quantity_title(col);
  p.empty_note = "no column '" + col + "'";
  return p;
}

}  // namespace

std::string quantity_title(const std::string& n) {
  static const std::map<std::string, std::string> m = {
      {"z", "z / d"},           {"phi", "φ"},          {"vx", "V_x / √(gd)"},       {"vy", "V_y / √(gd)"},
      {"vz", "V_z / √(gd)"},    {"T", "T / gd"},       {"Zc", "Z_c"},               {"chi", "χ"},
      {"zeta", "⟨χ⟩⟨Z_c⟩"},     {"theta_deg", "θ (°)"}, {"mu", "μ"},                {"k_n", "k_n (mg/d)"},
      {"H_nominal", "H / d"},   {"H_measured", "H / d (measured)"}, {"e_n", "e_n"}, {"t", "t / √(d/g)"},
      {"ke", "kinetic energy per grain (mgd)"}, {"vx_mean", "⟨v_x⟩ / √(gd)"}, {"summary.bagnold.A", "A (Bagnold)"},
      {"bagnold.A", "A (Bagnold)"}};
  auto it = m.find(n);
  return it == m.end() ? n : it->second;
}

Figure profiles_figure(const RunData& run) {
  if (!run.profiles) throw RenderError("run folder '" + run.dir + "' has no readable profiles.csv");
  const Columns& c = *run.profiles;
  Figure f;
  f.width = 1800;
  f.height = 1100;
  f.columns = 3;
  std::string title = run_title(run);
  const double t0 = summary_number(run.summary, "averaging_window.t_start");
  const double t1 = summary_number(run.summary, "averaging_window.t_end");
  if (std::isfinite(t0) && std::isfinite(t1)) title += "    averaged over t = " + fmt(t0) + " to " + fmt(t1) + " √(d/g)";
  f.title = title;
  const std::string zt = quantity_title("z");
  for (const std::string col : {"phi", "vx", "T", "Zc", "chi"}) {
    Panel p = profile_panel(col, zt);
    Curve k = column_curve(c, "z", col, curve_colour(0), true);
    k.points = true;
    k.line = true;
    k.width = 1.5f;
    k.label = "simulation";
    p.curves.push_back(k);
    if (col == "vx") {
      const double A = summary_number(run.summary, "bagnold.A");
      const double H = bagnold_height(run);
      if (std::isfinite(A) && std::isfinite(H)) {
        // The paper's Eq. (Bagnold): V_x/√(gd) = A [ H^{3/2} − (H − z)^{3/2} ], z from the base.
        Curve b;
        b.colour = curve_colour(1);
        b.width = 2.5f;
        const double r2 = summary_number(run.summary, "bagnold.r2");
        b.label = "Bagnold fit, A = " + fmt(A, "%.3g") + (std::isfinite(r2) ? ", r² = " + fmt(r2, "%.3f") : "");
        for (int i = 0; i <= 100; ++i) {
          const double z = H * i / 100.0;
          b.x.push_back(z);
          b.y.push_back(A * (std::pow(H, 1.5) - std::pow(H - z, 1.5)));
        }
        p.curves.push_back(b);
        p.legend = true;
      }
    }
    f.panels.push_back(p);
  }
  return f;
}

Figure timeseries_figure(const RunData& run) {
  if (!run.timeseries) throw RenderError("run folder '" + run.dir + "' has no readable timeseries.csv");
  const Columns& c = *run.timeseries;
  Figure f;
  f.width = 1600;
  f.height = 1000;
  f.columns = 1;
  f.title = run_title(run);
  const double t0 = summary_number(run.summary, "averaging_window.t_start");
  const double t1 = summary_number(run.summary, "averaging_window.t_end");
  for (const std::string col : {"ke", "vx_mean"}) {
    Panel p;
    p.x_title = quantity_title("t");
    p.y_title = quantity_title(col);
    p.empty_note = "no column '" + col + "'";
    Curve k = column_curve(c, "t", col, curve_colour(0), false);
    k.width = 1.5f;
    p.curves.push_back(k);
    if (std::isfinite(t0) && std::isfinite(t1) && t1 > t0) {
      p.spans.push_back({t0, t1, "averaging window"});
      p.legend = true;
    }
    f.panels.push_back(p);
  }
  return f;
}

Figure profile_overlay_figure(const std::vector<RunData>& runs, const std::vector<std::string>& labels,
                              const OverlayOptions& o) {
  Figure f;
  f.width = 1800;
  f.height = 1100;
  f.columns = std::min<int>(3, std::max<int>(1, int(o.columns.size())));
  f.title = "profiles of " + std::to_string(runs.size()) + " runs";
  for (std::size_t q = 0; q < o.columns.size(); ++q) {
    Panel p = profile_panel(o.columns[q], o.z_over_h ? "z / H" : quantity_title("z"));
    for (std::size_t k = 0; k < runs.size(); ++k) {
      if (!runs[k].profiles) continue;
      Curve c = column_curve(*runs[k].profiles, "z", o.columns[q], curve_colour(k), false);
      c.label = k < labels.size() && !labels[k].empty() ? labels[k] : runs[k].name;
      const double h = run_height(runs[k]);
      if (o.z_over_h)
        for (double& z : c.x) z = std::isfinite(h) ? z / h : NAN;
      const double A = summary_number(runs[k].summary, "bagnold.A"), hb = bagnold_height(runs[k]);
      const bool fit = o.columns[q] == "vx" && std::isfinite(A) && std::isfinite(hb);
      if (fit) {  // as in the paper: symbols the simulation, solid lines the Bagnold fit
        c.line = false;
        c.points = true;
      }
      p.curves.push_back(c);
      if (fit) {
        Curve b;
        b.colour = c.colour;
        b.width = 1.5f;
        for (int i = 0; i <= 100; ++i) {
          const double z = hb * i / 100.0;
          b.x.push_back(o.z_over_h && std::isfinite(h) ? z / h : z);
          b.y.push_back(A * (std::pow(hb, 1.5) - std::pow(hb - z, 1.5)));
        }
        p.curves.push_back(b);
      }
    }
    p.legend = q == 0;
    f.panels.push_back(p);
  }
  // The paper's inset of Fig. 5 (b): T over its maximum near the base, whose height does not
  // depend on H.
  if (std::find(o.columns.begin(), o.columns.end(), "T") != o.columns.end()) {
    Panel p = profile_panel("T", o.z_over_h ? "z / H" : quantity_title("z"));
    p.y_title = "T / T_max (T_max: the maximum near the base)";
    for (std::size_t k = 0; k < runs.size(); ++k) {
      if (!runs[k].profiles) continue;
      Curve c = column_curve(*runs[k].profiles, "z", "T", curve_colour(k), false);
      const double h = run_height(runs[k]);
      double tmax = 0;  // the maximum in the lower half: the surface's rise is not the base's peak
      for (std::size_t i = 0; i < c.x.size(); ++i)
        if ((!std::isfinite(h) || c.x[i] < 0.5 * h) && std::isfinite(c.y[i])) tmax = std::max(tmax, c.y[i]);
      for (double& t : c.y) t = tmax > 0 ? t / tmax : NAN;
      if (o.z_over_h)
        for (double& z : c.x) z = std::isfinite(h) ? z / h : NAN;
      p.curves.push_back(c);
    }
    f.panels.push_back(p);
  }
  return f;
}

double depth_average(const RunData& run, const std::string& column, const DepthRange& r) {
  if (!run.profiles) return NAN;
  const auto* z = run.profiles->get("z");
  const auto* v = run.profiles->get(column);
  if (!z || !v) return NAN;
  const double h = run_height(run);
  double sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < z->size(); ++k) {
    const double zk = (*z)[k];
    if (std::isfinite(h) && (zk < r.lo * h || zk > r.hi * h)) continue;
    if (!std::isfinite((*v)[k])) continue;
    sum += (*v)[k];
    ++n;
  }
  return n ? sum / n : NAN;
}

double run_quantity(const RunData& run, const std::string& q, const DepthRange& r) {
  if (q.rfind("summary.", 0) == 0) return summary_number(run.summary, q.substr(8));
  if (q == "zeta") return depth_average(run, "chi", r) * depth_average(run, "Zc", r);
  return depth_average(run, q, r);
}

Figure parameter_figure(const std::vector<RunData>& runs, const std::string& parameter,
                        const std::vector<std::string>& quantities, const DepthRange& r) {
  Figure f;
  f.width = 1800;
  f.height = 1100;
  f.columns = std::min<int>(3, std::max<int>(1, int(quantities.size())));
  f.title = "depth averages (" + fmt(r.lo, "%.2g") + " H ≤ z ≤ " + fmt(r.hi, "%.2g") + " H) of " +
            std::to_string(runs.size()) + " runs against " + quantity_title(parameter);
  for (const auto& q : quantities) {
    // An adaptive run that never became steady (settled = not_relaxed): drawn hollow, apart
    // from the others (docs/reproduction.md leaves it out of every verdict).
    std::vector<std::pair<double, double>> pts, hollow;
    for (const auto& run : runs) {
      const double x = summary_number(run.summary, parameter), y = run_quantity(run, q, r);
      if (std::isfinite(x) && std::isfinite(y)) (never_steady(run.summary) ? hollow : pts).push_back({x, y});
    }
    std::sort(pts.begin(), pts.end());
    Panel p;
    p.x_title = quantity_title(parameter);
    const std::string t = quantity_title(q);
    p.y_title = q.rfind("summary.", 0) == 0 || q == "zeta" ? t : "⟨" + t + "⟩";
    p.empty_note = "no values of '" + q + "' against '" + parameter + "'";
    Curve c;
    c.colour = curve_colour(0);
    c.points = true;
    for (auto& [x, y] : pts) c.x.push_back(x), c.y.push_back(y);
    p.curves.push_back(c);
    if (!hollow.empty()) {
      Curve h = c;
      h.x.clear(), h.y.clear();
      h.hollow = true;
      h.label = "not steady (longest relaxation reached)";
      for (auto& [x, y] : hollow) h.x.push_back(x), h.y.push_back(y);
      p.curves.push_back(h);
      p.legend = true;
    }
    f.panels.push_back(p);
  }
  return f;
}

std::vector<std::string> plot_run(const std::string& dir, const std::string& out_dir, std::vector<std::string>* notes) {
  std::vector<std::string> written;
  const RunData run = load_run(dir);
  if (notes) notes->insert(notes->end(), run.notes.begin(), run.notes.end());
  if (run.profiles) {
    const std::string p = out_dir + "/profiles.png";
    write_figure(profiles_figure(run), p);
    written.push_back(p);
  }
  if (run.timeseries) {
    const std::string p = out_dir + "/timeseries.png";
    write_figure(timeseries_figure(run), p);
    written.push_back(p);
  }
  return written;
}

}  // namespace chute
