#pragma once
// What observers read: the engine's view at a step and where the flow stands in its chute run
// (the inclination, the base height that is z = 0 of profiles, the protocol's stage). The run
// driver (run/runner) or the live session fills the chute's part; the engine knows none of it.
#include <string>

#include "engine/snapshot.hpp"

namespace chute {

struct Snapshot : EngineView {
  double theta_deg = 0.0;  // inclination of the chute (gravity tilted about y)
  double z_base = 0.0;     // base surface height: z = 0 of profiles
  std::string stage;
  bool measuring = false;  // the current stage is one in which observers average
};

}  // namespace chute
