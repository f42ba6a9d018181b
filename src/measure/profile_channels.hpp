#pragma once
// The raw sums a profile sample adds, per depth bin ("channels") and for the whole layer
// ("globals"). Every profile and every derived number is a function of these sums totalled
// over samples, which is what makes block jackknife errors possible for all of them.
#include <cstdint>
#include <vector>

namespace chute {

namespace chan {
enum : int {
  Vol,         // Σ volume of every grain (base included) inside the bin (exact slab volume)
  VolFlow,     // same, flowing grains only
  Mass,        // Σ m of flowing grains whose centre is in the bin
  Mvx, Mvy, Mvz,                      // Σ m v_a
  Mvxx, Mvyy, Mvzz, Mvxy, Mvxz, Mvyz,  // Σ m v_a v_b
  Grains,      // number of flowing grains (centre in the bin)
  ContactEnds, // contacts of those grains (base contacts included)
  Contacts,    // contacts whose contact point is in the bin (base–base pairs excluded)
  Sliding,     // of which sliding
  PowSliding, PowNormal, PowTangential,  // dissipation rates of those contacts
  Mobilized,   // Σ |F_t| / (μ |F_n|) of those contacts
  // Σ r_a f_b over contacts, shared between bins by the fraction of the branch vector's
  // z-extent inside each bin (r = x_i - x_j, f = force on i).
  Sxx, Sxy, Sxz, Syx, Syy, Syz, Szx, Szy, Szz,
  Hist0,       // first bin of the mobilised-friction histogram (n_hist channels)
};
inline int count(int n_hist) { return Hist0 + n_hist; }
}  // namespace chan

namespace glob {
enum : int {
  Ke,             // Σ ½ m v² of flowing grains
  Mvx,            // Σ m v_x
  GravityPower,   // Σ m g·v (rate of work of gravity)
  PowSliding, PowNormal, PowTangential,  // over every contact
  Contacts, Sliding,
  Count
};
}  // namespace glob

// One observation's sums. bins is laid out bin-major: bins[k * channels + c].
struct ProfileSample {
  int channels = 0;
  int nbins = 0;
  std::vector<double> bins;
  std::vector<double> globals = std::vector<double>(glob::Count, 0.0);

  void reset(int n_channels) {
    channels = n_channels;
    nbins = 0;
    bins.clear();
    globals.assign(glob::Count, 0.0);
  }
  // Pointer to bin k's channels, growing the sample if needed (k >= 0).
  double* at(int k) {
    if (k >= nbins) {
      nbins = k + 1;
      bins.resize(static_cast<std::size_t>(nbins) * channels, 0.0);
    }
    return &bins[static_cast<std::size_t>(k) * channels];
  }
};

}  // namespace chute
