#pragma once
// profiles.csv and profiles.h5 (layout: docs/formats-profiles.md): the profile module's report
// written, and a run's profiles read back for comparisons.
#include <string>

#include "measure/deviation.hpp"
#include "measure/profile_observer.hpp"
#include "measure/timeseries.hpp"

namespace chute {

inline constexpr int kProfilesFormatVersion = 1;

// Columns z,phi,vx,vy,vz,T,Zc,chi, then phi_err..chi_err, then every further profile and its
// error. Rows: the bins from the base surface (z = 0) up to the highest bin holding grain
// volume. A header only when there is no data.
std::string profiles_csv(const ProfileReport& r, const DepthBins& bins);

// Every bin (including those under the base surface), errors, the mobilisation histogram,
// the derived numbers, and the time series. Written atomically.
void write_profiles_h5(const std::string& path, const ProfileReport& r, const ProfileOptions& o,
                       const TimeSeries* series, double z_base);

// The depth profiles of profiles.h5. Throws RunTableError naming the file when it is missing
// or unreadable.
RunProfiles read_run_profiles(const std::string& profiles_h5);

}  // namespace chute
