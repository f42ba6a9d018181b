// Subcommand plot: the paper's figures from run folders (render/run_plots.hpp). One folder:
// its plots/profiles.png and plots/timeseries.png. Several: also overlays with one curve per
// run and, with --param, depth averages against that parameter.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "model/number_text.hpp"
#include "run/exit_codes.hpp"
#include "run_plots.hpp"

namespace chute {

namespace {

struct PlotArgs {
  std::vector<std::string> runs;
  std::string out = "plots", param, label, quantities;  // quantities "": phi,vx,T,Zc,chi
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

// A quantity every run can give: a profile column of each run's profiles.csv, zeta (for
// --param), or summary.<key> present in each summary.json. Anything else is refused (exit 2)
// rather than left out of the figure.
void check_quantities(const std::vector<RunData>& runs, const std::vector<std::string>& qs, bool param) {
  if (qs.empty()) throw InputError("--quantities is empty; allowed: profile columns such as phi,vx,T,Zc,chi");
  for (const auto& q : qs)
    for (const auto& r : runs) {
      const bool summary_key = q.rfind("summary.", 0) == 0;
      if (summary_key && !param) throw InputError("--quantities " + q + ": summary keys are drawn only with --param");
      if (summary_key) {
        if (!std::isfinite(summary_number(r.summary, q.substr(8))))
          throw InputError("--quantities " + q + ": run '" + r.dir + "' has no number " + q.substr(8) +
                           " in its summary.json");
        continue;
      }
      if (q == "zeta" && param) continue;
      if (!r.profiles || !r.profiles->get(q) || q == "z") {
        std::string cols;
        if (r.profiles)
          for (const auto& n : r.profiles->names) cols += (cols.empty() ? "" : ", ") + n;
        throw InputError("--quantities: unknown quantity '" + q + "' (run '" + r.dir + "'" +
                         (r.profiles ? " has profile columns " + cols : " has no profiles.csv") + ")" +
                         (param ? "; also allowed with --param: zeta, summary.<key>" : ""));
      }
    }
}

void check_parameter(const std::vector<RunData>& runs, const std::string& key, const char* option) {
  for (const auto& r : runs)
    if (!std::isfinite(summary_number(r.summary, key)))
      throw InputError(std::string(option) + " " + key + ": run '" + r.dir + "' has no number '" + key +
                       "' in its summary.json; allowed: a summary.json key such as mu, theta_deg, H_nominal");
}

// Where a run's own figures go: OUT itself for one run, OUT/<folder name> for several.
std::string run_figures_folder(const PlotArgs& a, std::size_t k, const std::vector<RunData>& runs) {
  if (runs.size() == 1) return a.out;
  std::string name = runs[k].name;
  for (std::size_t j = 0; j < k; ++j)
    if (runs[j].name == runs[k].name) name = runs[k].name + "-" + std::to_string(k + 1);
  return a.out + "/" + name;
}

int do_plot(const PlotArgs& a) {
  namespace fs = std::filesystem;
  int written = 0;
  try {
    for (const auto& r : a.runs)
      if (!fs::is_directory(r)) throw InputError("no run folder '" + r + "'");
    if (!(a.depth_lo < a.depth_hi))
      throw InputError("--depth-lo " + number_text(a.depth_lo) + " must be below --depth-hi " + number_text(a.depth_hi));
    std::error_code ec;
    if (fs::exists(a.out, ec) && !fs::is_directory(a.out, ec))
      throw InputError("--out '" + a.out + "' is a file; allowed: a folder for the figures");
    std::vector<RunData> runs;
    for (const auto& r : a.runs) {
      runs.push_back(load_run(r));
      for (const auto& in : a.runs)
        if (fs::equivalent(in, a.out, ec))
          throw InputError("--out '" + a.out + "' is the run folder '" + in +
                           "'; plot writes its figures elsewhere (name another folder)");
    }
    const std::vector<std::string> qs = split(a.quantities.empty() ? "phi,vx,T,Zc,chi" : a.quantities);
    const std::string label_key = a.label.empty() ? a.param : a.label;
    if (!a.param.empty()) check_parameter(runs, a.param, "--param");
    if (!a.label.empty()) check_parameter(runs, a.label, "--label");
    if (runs.size() > 1 || !a.quantities.empty()) check_quantities(runs, qs, !a.param.empty());
    std::vector<std::string> labels;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      std::vector<std::string> notes;
      for (const auto& f : plot_run(runs[k].dir, run_figures_folder(a, k, runs), &notes))
        std::printf("%s\n", f.c_str()), ++written;
      for (const auto& n : notes) std::fprintf(stderr, "%s: %s\n", runs[k].dir.c_str(), n.c_str());
      const double v = label_key.empty() ? NAN : summary_number(runs[k].summary, label_key);
      labels.push_back(std::isfinite(v) ? quantity_title(label_key) + " = " + number_text(v) : runs[k].name);
    }
    if (runs.size() > 1) {
      OverlayOptions o;
      o.columns.clear();
      for (const auto& q : qs)  // overlays: profile columns only
        if (q != "zeta" && q.rfind("summary.", 0) != 0) o.columns.push_back(q);
      o.z_over_h = a.z_over_h;
      const std::string p = a.out + "/profiles_overlay.png";
      write_figure(profile_overlay_figure(runs, labels, o), p);
      std::printf("%s\n", p.c_str());
      ++written;
      if (!a.param.empty()) {
        const std::string pp = a.out + "/depth_averages.png";
        write_figure(parameter_figure(runs, a.param, qs, DepthRange{a.depth_lo, a.depth_hi}), pp);
        std::printf("%s\n", pp.c_str());
        ++written;
      }
    } else if (!a.param.empty()) {
      throw InputError("--param needs two or more run folders (one point is not a curve)");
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
  p->add_option("--out,-o", a->out,
                "Folder for every figure (default: plots; one run: OUT/profiles.png, OUT/timeseries.png; several: "
                "OUT/<run>/..., the overlays in OUT); run folders are never written");
  p->add_option("--param", a->param, "summary.json key to plot depth averages against (e.g. mu, theta_deg)");
  p->add_option("--label", a->label, "summary.json key naming the curves (default: --param, else folder names)");
  p->add_option("--quantities", a->quantities,
                "Comma-separated profile columns (default phi,vx,T,Zc,chi; with --param also zeta, summary.<key>); "
                "an unknown one is an error");
  p->add_flag("--z-over-h", a->z_over_h, "Overlays against z/H instead of z/d");
  p->add_option("--depth-lo", a->depth_lo, "Depth averages from this fraction of H")->check(num_range(0.0, 2.0));
  p->add_option("--depth-hi", a->depth_hi, "Depth averages up to this fraction of H")->check(num_range(0.0, 2.0));
  p->callback([a] { std::exit(do_plot(*a)); });
}

}  // namespace chute
