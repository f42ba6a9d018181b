#pragma once
// The demo's fidelity-search instrument (`chutelab demo-probe`): the depth averages of the
// flowing layer at every sample (⟨V_x⟩, ⟨T⟩, ⟨Z_c⟩, ⟨χ⟩, ζ), as a time series over the whole run
// to watch the relaxation, and their time averages over the measuring stages with block
// errors and the drift between the window's halves. Values and errors come from the profile
// module's estimator (measure/layer_averages), so they are the paper's definitions; unlike
// the profile module's summary, the average starts with the first measuring stage, whatever
// the regime judge says. It only reads snapshots.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "measure/layer_averages.hpp"
#include "measure/observer.hpp"

namespace chute {

// One instant of the flowing layer.
struct DemoSample {
  double t = 0;
  bool measuring = false;
  LayerAverages a;  // depth averages, profile module's definitions
  double ke = 0;    // translational kinetic energy per flowing grain, mgd
};

struct DemoSamplerOptions {
  std::int64_t interval = 1;      // steps between samples
  int blocks = 8;                 // jackknife blocks of the standard error
  std::string live_csv;           // "" = none; else each sample is appended here as it is taken
};

class DemoSampler : public Observer {
 public:
  DemoSampler(DemoSamplerOptions o, LayerEstimator est);
  const char* name() const override { return "demo_sampler"; }
  std::int64_t interval() const override { return opt_.interval; }
  bool needs_contacts() const override { return true; }
  void observe(const Snapshot& s) override;
  // Adds summary["demo_sampler"]: averages, averages_err, averages_drift, averaging_window and
  // dissipation_window (shares of the energy dissipated by mechanism, from the engine's tallies).
  void finish(const Snapshot& s, nlohmann::json& summary) override;

  const std::vector<DemoSample>& series() const { return series_; }
  std::string series_csv() const;

 private:
  nlohmann::json drifts() const;
  DemoSamplerOptions opt_;
  LayerEstimator est_;
  LayerWindow window_;
  std::vector<DemoSample> series_;
  // The engine's exact energy tallies at the first and the last measured sample.
  EnergyTally e_first_, e_last_;
  bool have_first_ = false;
};

}  // namespace chute
