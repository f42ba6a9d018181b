#pragma once
// Depth-profile tools on bin arrays: moving averages, local slopes, the flowing layer's
// extent (bulk region by volume quantiles, measured height from the φ profile), depth
// averages over [0, H] and the position of the granular-temperature maximum.
#include <vector>

#include "measure/depth_bins.hpp"

namespace chute {

// Centred moving average over `width` bins (odd; NaNs are skipped, all-NaN windows give NaN).
std::vector<double> moving_average(const std::vector<double>& v, int width);

// Slope dv/dz at each bin from a least-squares line over the bins within ±half_width of it
// (NaN where fewer than two finite values).
std::vector<double> local_slope(const std::vector<double>& z, const std::vector<double>& v,
                                double half_width);

// Height above the base where the cumulative ∫_0^z phi dz reaches fraction q of its total
// (bins from z = 0 up; linear inside a bin). NaN if the total is zero.
double volume_quantile(const DepthBins& b, const std::vector<double>& phi, double q);

// Highest height where `smoothed` falls through `level`, found scanning down from the top
// (linear between bin centres). NaN if it never reaches level.
double surface_height(const DepthBins& b, const std::vector<double>& smoothed, double level);

// Mean of v over [z0, z1]: bins weighted by their overlap with the interval, bins with a
// non-finite value left out. NaN if nothing is left.
double interval_average(const DepthBins& b, const std::vector<double>& v, double z0, double z1);

// Position and value of the maximum of v among bins whose centre lies in [z0, z1], refined
// by a parabola through the neighbours.
void interval_maximum(const DepthBins& b, const std::vector<double>& v, double z0, double z1,
                      double* z_at, double* v_max);

}  // namespace chute
