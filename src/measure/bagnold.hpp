#pragma once
// Least-squares fit of a velocity profile to the paper's Eq. (2), Bagnold scaling:
//   V_x / sqrt(g d) = A [ (H/d)^{3/2} - ((H - z)/d)^{3/2} ],
// with H given (measured or nominal flow height). One parameter: A = Σ f V / Σ f², f the
// bracket, over the points with 0 < z < H and a finite V.
#include <algorithm>
#include <cmath>
#include <vector>

namespace chute {

struct BagnoldFit {
  double A = 0.0;
  double r2 = 0.0;  // 1 - SS_res / SS_tot over the fitted points
  int points = 0;
};

BagnoldFit bagnold_fit(const std::vector<double>& z, const std::vector<double>& vx, double H);

inline double bagnold_profile(double A, double H, double z) {
  return A * (std::pow(H, 1.5) - std::pow(std::max(0.0, H - z), 1.5));
}

}  // namespace chute
