#include "io/observer_files.hpp"

#include "io/profile_files.hpp"
#include "io/run_folder.hpp"

namespace chute {

void ProfileFilesObserver::finish(const Snapshot& s, nlohmann::json& summary) {
  const ProfileReport r = report();
  add_profile_summary(r, options(), summary);
  write_text_atomic(dir_ + "/profiles.csv", profiles_csv(r, options().sampler.bins));
  write_profiles_h5(dir_ + "/profiles.h5", r, options(), series() ? &series()->series() : nullptr, s.z_base);
}

void TimeSeriesFileObserver::finish(const Snapshot& s, nlohmann::json& summary) {
  TimeSeriesObserver::finish(s, summary);
  write_text_atomic(dir_ + "/timeseries.csv", series().csv());
}

}  // namespace chute
