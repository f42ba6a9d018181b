#pragma once
// The engine: grains, pair list, contact law and the velocity-Verlet step loop. It knows
// gravity as a vector and nothing of scenes, chutes, stages or output; drivers advance it and
// read its view.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/box.hpp"
#include "engine/grains.hpp"
#include "engine/model_params.hpp"
#include "engine/pair_list.hpp"
#include "engine/snapshot.hpp"
#include "engine/step_profile.hpp"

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
  Vec3 gravity = Vec3(0.0, 0.0, -1.0);  // the stored forces include it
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
  // The body force per unit mass (straight down, magnitude 1, until set).
  void set_gravity(const Vec3& g);

  void advance(std::int64_t nsteps);  // plain steps, no contact records
  void advance_recording();            // one step that also records every contact

  EngineView view() const;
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
  Vec3 gravity() const { return grav_; }
  std::int64_t neighbor_builds() const { return nb_.builds(); }
  int threads() const { return opt_.threads; }
  std::size_t memory_bytes() const;  // grains, pair list, history, buffers
  // Per-thread timings of the step loop, when CHUTELAB_STEP_PROFILE=1 (else null).
  const StepProfile* step_profile() const;

 private:
  template <class F>
  void with_law(F&& f) const;
  template <class L>
  void run(const L& law, std::int64_t nsteps, bool record_last);
  template <class L>
  class StepLoop;  // one call's steps (engine.cpp)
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
  Vec3 grav_ = Vec3(0.0, 0.0, -1.0);
  double drift_bound_ = 0.0;  // bound on any grain's displacement since the last build
  double time_ = 0.0;
  std::int64_t step_ = 0;
};

}  // namespace chute
