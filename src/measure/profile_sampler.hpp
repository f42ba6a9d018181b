#pragma once
// Turns one snapshot into the raw sums of a profile sample (see profile_channels.hpp):
// grain volumes per bin (exact sphere–slab volumes), mass-weighted velocity moments and
// grain counts binned at the grain centre, and contact quantities (counts, sliding flags,
// dissipation rates, friction mobilisation) at the contact point, contact stress shared
// along the branch vector.
#include "measure/snapshot.hpp"
#include "measure/depth_bins.hpp"
#include "measure/profile_channels.hpp"

namespace chute {

struct SamplerOptions {
  DepthBins bins;
  int n_hist = 10;     // bins of the |F_t| / (μ |F_n|) histogram over [0, 1]
  double z_max = 1e9;  // d above the base: anything higher is left out of the bins
};

// Sums of one snapshot. Contact channels stay zero unless s.contacts is set.
// Things below bin 0 are handled as documented in docs/measurements.md: slab volumes and
// stress shares below bin 0 are dropped (they are local densities); grains and contact points
// below bin 0 are counted in bin 0 (so totals such as the dissipation stay complete).
void sample_profiles(const Snapshot& s, const SamplerOptions& opt, ProfileSample& out);

// The two halves, for tests.
void sample_grains(const Snapshot& s, const SamplerOptions& opt, ProfileSample& out);
void sample_contacts(const Snapshot& s, const SamplerOptions& opt, ProfileSample& out);

}  // namespace chute
