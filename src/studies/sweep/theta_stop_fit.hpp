#pragma once
// The usual fit of the arrest angle against flow height (Pouliquen's form, paper Sec. 2):
//     tan θ_stop(H) = tan θ1 + (tan θ2 − tan θ1) / (1 + H / (A d)),
// θ1 the angle for thick layers, θ2 for thin ones, A the length over which it changes.
// Weighted least squares in degrees (Eigen's Levenberg–Marquardt), each θ_stop with the error
// of its bracket (a bracket of width w: a uniform distribution, σ = w / √12); A is fitted as
// ln A so that it stays positive. Errors from the covariance (JᵀJ)⁻¹, scaled by χ²/dof when
// that exceeds 1 (the scatter is larger than the brackets say).
#include <string>
#include <vector>

namespace chute {

struct ThetaStopPoint {
  double h = 0;          // d
  double theta = 0;      // deg, the bracket's midpoint
  double sigma = 0;      // deg
};

struct ThetaStopFit {
  bool ok = false;
  std::string error;     // why there is no fit
  double theta1 = 0, theta2 = 0, a = 0;              // deg, deg, d
  double theta1_err = 0, theta2_err = 0, a_err = 0;
  double chi2 = 0;
  int dof = 0;
  double at(double h) const;  // θ_stop (deg) of the fitted curve
};

ThetaStopFit fit_theta_stop(const std::vector<ThetaStopPoint>& pts);

}  // namespace chute
