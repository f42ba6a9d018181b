#pragma once
// The demo's fidelity-search instrument, kept beside the profile module's summary.json
// `averages` (which the demo itself reports) as a second, simpler estimate: depth averages of the flowing layer sampled on record steps (⟨V_x⟩, local ⟨T⟩, ⟨Z_c⟩, ⟨χ⟩,
// ζ = ⟨χ⟩⟨Z_c⟩), a time series over the whole run (to see relaxation), and time averages over
// the measuring stages with block standard errors. It only reads snapshots.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "measure/observer.hpp"

namespace chute {

// One instant of the flowing layer.
struct DemoSample {
  double t = 0;
  bool measuring = false;
  double vx = 0;        // mass-weighted mean streamwise velocity, sqrt(gd)
  double T = 0;         // local granular temperature (about each depth bin's mean), mass-weighted, gd
  double T_layer = 0;   // velocity variance over the whole layer (includes the shear profile), gd
  double Zc = 0;        // contacts per flowing grain (a base contact counts once)
  double chi = 0;       // fraction of contacts at the Coulomb limit
  double zeta = 0;      // chi * Zc
  double ke = 0;        // translational kinetic energy per flowing grain, mgd
};

// Mean of a time series with the standard error from block means, and the drift between
// the window's halves (relative to the mean): a steady flow has |drift| within a few errors.
// err is NaN when there are fewer samples than blocks.
struct BlockStat {
  double mean = 0, err = 0, drift = 0;
  int blocks = 0;
  std::size_t samples = 0;
};
BlockStat block_stat(const std::vector<double>& v, int blocks);

struct DemoSamplerOptions {
  std::int64_t interval = 1;  // steps between samples
  double bin_width = 0.5;     // d: depth bins for the local temperature
  int blocks = 8;             // blocks of the standard error
  std::string live_csv;       // "" = none; else each sample is appended here as it is taken
};

class DemoSampler : public Observer {
 public:
  explicit DemoSampler(DemoSamplerOptions o) : opt_(o) {}
  const char* name() const override { return "demo_sampler"; }
  std::int64_t interval() const override { return opt_.interval; }
  bool needs_contacts() const override { return true; }
  void observe(const Snapshot& s) override;
  // Adds summary["demo_sampler"]: averages, averages_err, averages_drift, averaging_window and
  // dissipation_window (shares of the energy dissipated by mechanism, from the engine's tallies).
  void finish(const Snapshot& s, nlohmann::json& summary) override;

  const std::vector<DemoSample>& series() const { return series_; }
  BlockStat stat(double DemoSample::*field) const;
  std::string series_csv() const;

 private:
  DemoSamplerOptions opt_;
  std::vector<DemoSample> series_;
  // The engine's exact energy tallies at the first and the last measured sample.
  EnergyTally e_first_, e_last_;
  bool have_first_ = false;
};

DemoSample sample_flow(const Snapshot& s, double bin_width);

}  // namespace chute
