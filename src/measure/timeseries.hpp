#pragma once
// The run's time series: one row per observation over the whole run (every stage), from
// which the flow regime is judged and which is saved as timeseries.csv and in profiles.h5.
#include <cstdint>
#include <string>
#include <vector>

#include "measure/snapshot.hpp"

namespace chute {

struct TimeSeries {
  // Per row. Energies are per flowing grain (m g d); z_com is above the base surface.
  std::vector<double> t, theta, ke, ke_rot, vx_mean, z_com, zc, chi;
  std::vector<double> e_elastic, w_gravity, e_dissipated;  // cumulative tallies since t = 0
  std::vector<std::int32_t> stage;  // index into stage_names
  std::vector<std::uint8_t> measuring;
  std::vector<std::string> stage_names;

  std::size_t size() const { return t.size(); }
  // Adds the row of snapshot s (zc and chi are NaN unless s carries contacts).
  void append(const Snapshot& s);
  int stage_index(const std::string& name);  // adds the name if new
  std::string csv() const;
  // Rows with from <= t <= to, as index range [first, last).
  void range(double from, double to, std::size_t* first, std::size_t* last) const;
};

// Column names of timeseries.csv, in order (the first four are fixed: t,stage,ke,vx_mean).
const std::vector<std::string>& timeseries_columns();

}  // namespace chute
