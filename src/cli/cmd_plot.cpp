// Subcommand plot: the paper's figures from run folders (render/run_plots.hpp). One folder:
// its plots/profiles.png and plots/timeseries.png. Several: also overlays with one curve per
// run and, with --param, depth averages against that parameter.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "cli/commands.hpp"
#include "run/exit_codes.hpp"
#include "run_plots.hpp"

namespace chute {

namespace {

struct PlotArgs {
  std::vector<std::string> runs;
  std::string out = "plots", param, label, quantities = "phi,vx,T,Zc,chi";
  bool z_over_h = false;
  double depth_lo = 0.0, depth_hi = 1.0;
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream in(s);
  for (std::string x; std::getline(in, x, ',');)
    if (!x.empty()) v.push_back(x);
  return v;
}

int do_plot(const PlotArgs& a) {
  namespace fs = std::filesystem;
  int written = 0;
  try {
    for (const auto& r : a.runs)
      if (!fs::is_directory(r)) throw InputError("no run folder '" + r + "'");
    if (!(a.depth_lo < a.depth_hi)) {
      char b[160];
      std::snprintf(b, sizeof b, "--depth-lo %g must be below --depth-hi %g", a.depth_lo, a.depth_hi);
      throw InputError(b);
    }
    std::vector<RunData> runs;
    std::vector<std::string> labels;
    for (const auto& r : a.runs) {
      std::vector<std::string> notes;
      for (const auto& f : plot_run(r, &notes)) std::printf("%s\n", f.c_str()), ++written;
      for (const auto& n : notes) std::fprintf(stderr, "%s: %s\n", r.c_str(), n.c_str());
      runs.push_back(load_run(r));
      const std::string key = a.label.empty() ? a.param : a.label;
      const double v = key.empty() ? NAN : summary_number(runs.back().summary, key);
      char buf[128];
      std::snprintf(buf, sizeof buf, "%s = %.4g", quantity_title(key).c_str(), v);
      labels.push_back(std::isfinite(v) ? buf : runs.back().name);
    }
    if (runs.size() > 1) {
      OverlayOptions o;
      o.columns.clear();
      for (const auto& q : split(a.quantities))  // overlays: profile columns only
        if (q != "zeta" && q.rfind("summary.", 0) != 0) o.columns.push_back(q);
      o.z_over_h = a.z_over_h;
      const std::string p = a.out + "/profiles_overlay.png";
      write_figure(profile_overlay_figure(runs, labels, o), p);
      std::printf("%s\n", p.c_str());
      ++written;
      if (!a.param.empty()) {
        auto q = split(a.quantities);
        const std::string pp = a.out + "/depth_averages.png";
        write_figure(parameter_figure(runs, a.param, q, DepthRange{a.depth_lo, a.depth_hi}), pp);
        std::printf("%s\n", pp.c_str());
        ++written;
      }
    }
  } catch (...) {
    return report_failure(std::current_exception());
  }
  if (written == 0) {
    std::fprintf(stderr, "error: nothing to plot (no profiles.csv or timeseries.csv)\n");
    return 1;
  }
  return 0;
}

}  // namespace

void add_plot_command(CLI::App& app) {
  auto a = std::make_shared<PlotArgs>();
  auto* p = app.add_subcommand("plot", "Profile and time-series plots of run folders; overlays and parameter panels for several");
  p->add_option("run_dirs", a->runs, "Run folders")->required();
  p->add_option("--out,-o", a->out, "Folder for the figures of several runs (default: plots)");
  p->add_option("--param", a->param, "summary.json key to plot depth averages against (e.g. mu, theta_deg)");
  p->add_option("--label", a->label, "summary.json key naming the curves (default: --param, else folder names)");
  p->add_option("--quantities", a->quantities,
                "Comma-separated profile columns (and, for --param, zeta or summary.<key>)");
  p->add_flag("--z-over-h", a->z_over_h, "Overlays against z/H instead of z/d");
  p->add_option("--depth-lo", a->depth_lo, "Depth averages from this fraction of H")->check(CLI::Range(0.0, 2.0));
  p->add_option("--depth-hi", a->depth_hi, "Depth averages up to this fraction of H")->check(CLI::Range(0.0, 2.0));
  p->callback([a] { std::exit(do_plot(*a)); });
}

}  // namespace chute
