#pragma once
// The classroom demo: the demo file's μ values run side by side (a few at a time, one thread
// each), then a table, the pictures (demo_render.hpp) and a plain-language summary with the
// numbers. Everything is read back from the runs' summary.json files.
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "classroom/demo_file.hpp"
#include "run/run.hpp"

namespace chute {

struct DemoArgs {
  std::string file;                // demo file (default scenes/demo/mu_paradox.toml)
  std::string out;                 // demo folder (default runs/demo)
  std::vector<std::string> sets;   // scene overrides for every run, after the file's own
  int parallel = 0;                // runs at a time (0 = demo.parallel)
  bool force = false;
  bool quiet = false;
  bool render = true;              // pictures, movie and plot (when render/ is built in)
  double progress_interval = 30;   // wall seconds between progress lines
};

// A value and its standard error (NaN error when unknown).
struct Measured {
  double v = 0, err = 0;
};

// One panel's numbers, read from its run's summary.json.
struct DemoPoint {
  double mu = 0;
  std::string dir;
  int rc = 0;                       // exit code of the run
  Measured vx, T, Zc, chi, zeta, phi;
  double drift_vx = 0, drift_T = 0; // relative change between the window's halves (if known)
  bool has_phi = false;
  bool has_dissipation = false;
  double sliding_share = 0, normal_share = 0;  // of the energy dissipated in the window
  std::string averages_source, dissipation_source, regime;
  double wall_s = 0, cpu_s = 0;
  double t_window = 0;              // length of the averaging window, sqrt(d/g)
};
DemoPoint point_from_summary(double mu, const nlohmann::json& summary);

// Does the quantity fall then rise with μ, beyond the error bars (non-overlapping 1σ bars)?
struct DemoTrend {
  std::size_t i_min = 0;     // index (in μ order) of the smallest value
  bool falls = false;        // some lower μ lies above the minimum, bars not overlapping
  bool rises = false;        // some higher μ lies above the minimum, bars not overlapping
  double z_fall = 0, z_rise = 0;  // the largest such differences in combined standard errors
  bool non_monotonic() const { return falls && rises; }
};
DemoTrend trend(const std::vector<DemoPoint>& by_mu, Measured DemoPoint::*q);

// Numbers as the summary prints them (the test formats the runs' values the same way).
std::string fmt_measured(const Measured& m);
std::string fmt_value(double v, int digits = 3);

// One line saying what the runs showed (summary, plot and pictures): "More grain friction,
// yet a faster and hotter flow beyond μ ≈ 0.7" only when both trends are non-monotonic beyond
// their error bars, and what was seen otherwise.
std::string demo_headline(const std::vector<DemoPoint>& by_mu);

std::string demo_summary_text(const DemoSpec& spec, const nlohmann::json& flow, const std::vector<DemoPoint>& by_mu);
std::string demo_table_markdown(const std::vector<DemoPoint>& by_mu);

struct DemoResult {
  std::vector<DemoPoint> points;  // in μ order
  std::string summary;            // the printed text
  std::vector<std::string> files; // what the demo wrote (besides the run folders)
  double wall_s = 0;
};

// One run of the demo: scene (with the μ's sets) → run folder with summary.json. Returns the
// exit code like run_scene().
using DemoRunFn = std::function<int(const RunArgs&, nlohmann::json*)>;
DemoRunFn default_demo_run();

// Returns the exit code: 0, 2 for bad input, 1 when a run failed (the others still report).
int run_demo(const DemoArgs& a, DemoResult* result = nullptr, DemoRunFn run = default_demo_run());

std::string default_demo_file();

}  // namespace chute
