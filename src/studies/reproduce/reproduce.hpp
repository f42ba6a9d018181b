#pragma once
// `chutelab reproduce`: every figure of the paper from runs that reached their steady state
// (docs/reproduction.md). The figures' sweeps (scenes/converged/: continuation chains, adaptive
// stopping, θ_stop by bisection) run in order of their estimated cost, cheapest first, each a
// `chutelab sweep` child into DIR/<sweep name> (resumable: rerunning continues); then
// DIR/reproduction.md is written from what they hold: every figure with its plots, fidelity,
// cost and the regime of every run, and the statement table of scripts/reproduction_check.py,
// whose verdicts use only runs that settled.
#include <string>
#include <vector>

namespace chute {

struct FigureJob {
  std::string id;          // --figures names it: "2", "3-7a", "3-7b", "3-7c", "8-9", "10", "8-10k10", "validation"
  std::string title;
  std::string sweep_file;  // in the sweeps folder
  std::string folder;      // under DIR (the sweep's name; 8-9 and 10 share one)
};
const std::vector<FigureJob>& paper_figures();

// What a run of the adaptive protocol costs, in simulated time, for the dry run's estimate. The
// relaxation times are those of the Figs. 8-9 chain at the fast fidelity (H = 20, θ = 27.5°;
// docs/reproduction.md, "Time to figure"): μ = 0.5 from the erase relaxed in 589 τ, its
// warm-started neighbours in about 450 τ. The measurement is that of the protocol: every depth
// average reaches 2 % well before the stage's minimum (800 τ in scenes/converged/), so the minimum
// is what a point costs. The bisection's decision time is an estimate. A point's relaxation and
// measurement are never under their stage's minimum nor over its longest duration.
struct AdaptiveCost {
  double relax_fresh = 590.0;   // sqrt(d/g) after the erase stage, to the trend test's verdict
  double relax_warm = 450.0;    // from a neighbouring steady state (a chain's later points)
  double measure = 100.0;       // to converge_tol = 2 % (below the stage's minimum in practice)
  double decide = 150.0;        // a bisection run: to arrest for good or a sustained flow (estimate)
};

struct ReproduceOptions {
  std::string fidelity = "fast";       // fast: the sweep files' own; paper: --fidelity paper
  std::vector<std::string> figures;    // empty: all but "validation"
  std::string out;                     // default reproduction-<fidelity>
  std::string sweeps_dir;              // default <scenes>/converged
  std::string check_script;            // default <source>/scripts/reproduction_check.py
  std::string exe;                     // the chutelab binary
  int jobs = 1;
  bool dry_run = false, quiet = false;
};

// Runs (or, with dry_run, prices) the figures and writes DIR/reproduction.md. Exit code: 0 all
// ran, 1 some sweep had failed points, 2 bad options, 3 interrupted.
int reproduce(const ReproduceOptions& o);

// The estimated CPU seconds of what is left to run in a sweep (0 when it is finished), with the
// adaptive protocol.
double estimate_sweep_seconds(const std::string& sweep_file, const std::string& fidelity, const std::string& out_dir,
                              const AdaptiveCost& c = {});

// DIR/reproduction.md from the sweep folders under DIR.
std::string reproduction_report(const ReproduceOptions& o, const std::vector<FigureJob>& jobs);

}  // namespace chute
