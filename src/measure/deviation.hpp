#pragma once
// How far one run's results lie from a reference run's, and whether that is more than noise:
// the arithmetic of the speed–accuracy study (`chutelab tradeoff`, docs/accuracy.md).
//   depth averages and Bagnold A: dev = (x − x_ref) / |x_ref|, σ = sqrt(e² + e_ref²) / |x_ref|
//     (the two runs' block-jackknife errors combined as independent);
//   profiles: the relative L2 distance over the reference's bulk region,
//     dev = sqrt(Σ (p − p_ref)²) / sqrt(Σ p_ref²) over the bins whose centre lies in the bulk,
//     σ = sqrt(Σ (e² + e_ref²)) / sqrt(Σ p_ref²): the L2 distance two runs that differ only by
//     noise would show (the expectation of Σ Δ² is Σ (e² + e_ref²)).
// A deviation is significant when |dev| > 2σ; it is undecided when σ is unknown.
#include <map>
#include <string>
#include <vector>

#include "measure/run_table.hpp"

namespace chute {

struct Deviation {
  std::string observable;
  double value = 0, ref = 0;  // averages: the two values; profiles: NaN
  double dev = 0, sigma = 0;  // relative deviation (signed for averages, ≥ 0 for profiles), its noise
  int bins = 0;               // profiles: bins compared
  // 1: |dev| > 2σ; 0: within noise; -1: σ unknown or dev undefined.
  int significant() const;
};

inline constexpr double kSignificance = 2.0;  // |dev| > 2σ counts as a real difference

// The depth averages and Bagnold A compared (RunTable column names; X_err holds each error).
const std::vector<std::string>& deviation_averages();

// Row `run` against row `ref` of a run table, for every name of deviation_averages().
std::vector<Deviation> average_deviations(const RunTable& t, std::size_t run, std::size_t ref);

// Depth profiles of a run: bin centres and, per profile, its values and errors over every bin.
struct RunProfiles {
  std::vector<double> z;
  double z_bulk_lo = 0, z_bulk_hi = 0;  // the run's bulk region (NaN when not measured)
  std::map<std::string, std::vector<double>> value, error;
};
// (read from profiles.h5 by io/profile_files: read_run_profiles). Profiles compared by the
// study: profile_deviation_names().
// Every profile of the files except z, the mean-zero velocities vy and vz and the counts that
// scale with the box area (n_grains, n_contacts); in file order.
std::vector<std::string> profile_deviation_names();

// The relative L2 distance of one profile over z in [z_lo, z_hi] (bins matched by their centre;
// bins where either value is not finite are left out; an unknown error makes σ NaN).
Deviation profile_deviation(const std::string& name, const RunProfiles& run, const RunProfiles& ref, double z_lo,
                            double z_hi);

}  // namespace chute
