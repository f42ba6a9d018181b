#pragma once
// The measuring observers with their files: each computes and adds its summary entries as its
// measure/ base does, then writes its files into the run folder (measure computes, io writes).
#include <string>

#include "measure/profile_observer.hpp"
#include "measure/timeseries_observer.hpp"

namespace chute {

// profiles.csv and profiles.h5 (docs/formats-profiles.md).
class ProfileFilesObserver : public ProfileObserver {
 public:
  ProfileFilesObserver(ProfileOptions o, const TimeSeriesObserver* series, std::string run_dir)
      : ProfileObserver(std::move(o), series), dir_(std::move(run_dir)) {}
  void finish(const Snapshot& s, nlohmann::json& summary) override;

 private:
  std::string dir_;
};

// timeseries.csv.
class TimeSeriesFileObserver : public TimeSeriesObserver {
 public:
  TimeSeriesFileObserver(TimeSeriesOptions o, std::string run_dir)
      : TimeSeriesObserver(std::move(o)), dir_(std::move(run_dir)) {}
  void finish(const Snapshot& s, nlohmann::json& summary) override;

 private:
  std::string dir_;
};

}  // namespace chute
