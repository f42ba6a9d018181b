#pragma once
// The speed–accuracy study of one scene (`chutelab tradeoff`, docs/accuracy.md): a reference
// fidelity and, one axis at a time, the cheaper settings of that axis — stiffness k_n, steps per
// contact n_c (dt = t_c / n_c), box area, averaging time — as sweep points run by the sweep
// machinery. The first value of each ladder is the reference's.
//
// Warm start (prepare > 0): a dense flow takes hundreds of time units to become steady, which
// the stiff reference cannot afford. Then, per box size, one cheap preparation run (soft grains)
// relaxes the flow, and every ladder point starts from its final state (initial_state, no erase
// stage) and relaxes only `relax` time units at its own fidelity before averaging.
#include <string>
#include <vector>

#include "studies/sweep/sweep_spec.hpp"

namespace chute {

inline constexpr double kPaperStiffness = 5.6e6;  // k0, mg/d

struct TradeoffOptions {
  std::vector<std::string> axes = {"k_n", "n_c", "box", "t_avg"};
  std::vector<double> k_n = {kPaperStiffness, kPaperStiffness / 10, kPaperStiffness / 100, kPaperStiffness / 1000};
  std::vector<double> n_c = {100, 50, 20, 10};
  std::vector<double> box = {1.0, 0.5, 0.25};    // fractions of the scene's base area (L_x, L_y × sqrt)
  std::vector<double> t_avg = {1.0, 0.5, 0.25};  // fractions of the scene's averaging time
  double prepare = 0;      // warm start: relaxation time of the preparation runs (0: none)
  double prepare_k_n = 0;  // their stiffness (0: the scene's)
  double prepare_n_c = 20;
  double relax = -1;       // relaxation time of every ladder run (< 0: the scene's)
};

const std::vector<std::string>& tradeoff_axis_names();

struct TradeoffPoint {
  std::string name;   // folder name ("reference", "kn_k0-10", "nc_20", "box_0.5", "tavg_0.25")
  std::string axis;   // "" for the reference
  std::string setting;  // what differs from the reference ("k_n = k0/10"), "reference"
  double k_n = 0, n_c = 0, lx = 0, ly = 0, t_avg = 0, t_relax = 0;
  int prepare = -1;   // index of its preparation run (warm start), -1: none
};

struct TradeoffPlan {
  std::string scene;                 // absolute path of the scene
  std::string name;                  // the scene's name
  double lx = 0, ly = 0, t_measure = 0, t_relax = 0;  // the scene's
  std::vector<TradeoffPoint> points;  // [0] is the reference
  SweepSpec prepare;                  // preparation runs (no points without warm start)
  SweepSpec ladder;                   // one point per TradeoffPoint, same order
};

// Throws SceneError (exit code 2) for a bad scene or option. out_dir: where the runs go (the
// ladder points name their preparation run's final state there). link_prepared: give the ladder
// points their initial_state (false for a dry run before the preparation runs exist).
TradeoffPlan plan_tradeoff(const std::string& scene, const TradeoffOptions& o, const std::string& out_dir,
                           bool link_prepared);

// "k0", "k0/10", or the number.
std::string stiffness_label(double k);

}  // namespace chute
