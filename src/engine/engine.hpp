#pragma once
// The engine: grains, pair list, contact law and the velocity-Verlet step loop. It knows
// nothing of scenes, chutes or output; drivers advance it and observers read its snapshot.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/box.hpp"
#include "engine/grains.hpp"
#include "engine/model_params.hpp"
#include "engine/pair_list.hpp"
#include "engine/snapshot.hpp"

namespace chute {

struct EngineOptions {
  NeighborOptions neighbor;
  int threads = 1;
};

// Everything needed to continue a run bit for bit (see io/checkpoint).
struct EngineState {
  Grains grains;
  PairList list;
  std::vector<Vec3> x_at_build;
  double time = 0.0;
  std::int64_t step = 0;
  double theta_deg = 0.0;
  EnergyTally energy;
  std::int64_t builds = 0;
};

class Engine {
 public:
  Engine(Grains grains, Box box, ModelParams model, EngineOptions opt);
  // Continue from a saved state: no re-evaluation, so the trajectory continues exactly.
  Engine(EngineState state, Box box, ModelParams model, EngineOptions opt);
  ~Engine();
  Engine(Engine&&) noexcept;
  Engine& operator=(Engine&&) noexcept;

  // Parameter changes take effect at the next step; contact history is kept.
  void set_model(const ModelParams& p);
  void set_theta(double deg);  // gravity of magnitude 1 tilted by θ (flow along +x)
  void set_gravity(const Vec3& g);  // any other body force per unit mass
  void set_z_base(double z) { z_base_ = z; }  // reported in snapshots
  double z_base() const { return z_base_; }

  void advance(std::int64_t nsteps);  // plain steps, no contact records
  void advance_recording();            // one step that also records every contact

  Snapshot snapshot(const std::string& stage) const;
  EngineState state() const;

  const Grains& grains() const { return g_; }
  const Box& box() const { return box_; }
  const ModelParams& model() const { return p_; }
  const PairList& pairs() const { return list_; }
  const std::vector<ContactRecord>& records() const { return records_; }
  const EnergyTally& energy() const { return tally_; }
  double elastic_energy() const { return elastic_; }
  double time() const { return time_; }
  std::int64_t step() const { return step_; }
  double theta_deg() const { return theta_; }
  Vec3 gravity() const { return grav_; }
  std::int64_t neighbor_builds() const { return nb_.builds(); }
  int threads() const { return opt_.threads; }
  std::size_t memory_bytes() const;  // grains, pair list, history, buffers

 private:
  template <class F>
  void with_law(F&& f) const;
  template <class L>
  void run(const L& law, std::int64_t nsteps, bool record_last);
  void evaluate_setup();

  Grains g_;
  Box box_;
  ModelParams p_;
  EngineOptions opt_;
  PairList list_;
  NeighborBuilder nb_;
  // The step loop's working memory (the kernel's buffers, the threads' result slots, halo
  // flags and barrier), defined with the kernel in engine.cpp: includers of this header do
  // not compile the SIMD kernel.
  struct Workspace;
  std::unique_ptr<Workspace> ws_;
  std::vector<ContactRecord> records_;  // touching contacts of the last record step
  EnergyTally tally_;
  double elastic_ = 0.0;
  Vec3 grav_;
  double theta_ = 0.0;
  double z_base_ = 0.0;
  double drift_bound_ = 0.0;  // bound on any grain's displacement since the last build
  double time_ = 0.0;
  std::int64_t step_ = 0;
};

}  // namespace chute
