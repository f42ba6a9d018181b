// GCC 12 at -O3 with AVX-512 (-march=native) inlines Eigen's dense products and LU into this
// file and then warns, inside its own avx512fintrin.h, that a lane of a register "may be used
// uninitialised" (hundreds of lines): a known false positive of the intrinsics' undefined
// starting values, not of this code. Off for this file only, before any header.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "studies/sweep/theta_stop_fit.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

namespace chute {

namespace {

constexpr double kDeg = M_PI / 180.0;

double model(double h, double t1, double t2, double log_a) {
  const double a = std::exp(log_a);
  return std::atan(std::tan(t1 * kDeg) + (std::tan(t2 * kDeg) - std::tan(t1 * kDeg)) / (1.0 + h / a)) / kDeg;
}

// The residuals (θ_model − θ) / σ for Eigen's solver: parameters (θ1, θ2, ln A).
struct Residuals {
  using Scalar = double;
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  const std::vector<ThetaStopPoint>* pts;
  int inputs() const { return 3; }
  int values() const { return int(pts->size()); }
  int operator()(const Eigen::VectorXd& p, Eigen::VectorXd& r) const {
    for (std::size_t i = 0; i < pts->size(); ++i) {
      const auto& q = (*pts)[i];
      r[Eigen::Index(i)] = (model(q.h, p[0], p[1], p[2]) - q.theta) / q.sigma;
    }
    return 0;
  }
};

}  // namespace

double ThetaStopFit::at(double h) const { return model(h, theta1, theta2, std::log(a)); }

ThetaStopFit fit_theta_stop(const std::vector<ThetaStopPoint>& pts) {
  ThetaStopFit f;
  if (pts.size() < 4) {
    f.error = "needs at least 4 bracketed heights for 3 parameters, has " + std::to_string(pts.size());
    return f;
  }
  for (auto& p : pts)
    if (!(p.sigma > 0) || !(p.h > 0)) {
      f.error = "every point needs H > 0 and an error > 0";
      return f;
    }
  auto lo = std::min_element(pts.begin(), pts.end(), [](auto& a, auto& b) { return a.theta < b.theta; });
  auto hi = std::max_element(pts.begin(), pts.end(), [](auto& a, auto& b) { return a.theta < b.theta; });
  Eigen::VectorXd p(3);
  p << lo->theta - 1.0, hi->theta + 2.0, std::log(10.0);  // thick-layer angle below, thin above, A ~ 10 d
  Residuals r{&pts};
  Eigen::NumericalDiff<Residuals> nd(r);
  Eigen::LevenbergMarquardt<Eigen::NumericalDiff<Residuals>> lm(nd);
  const auto status = lm.minimize(p);
  if (status <= 0) {
    f.error = "the fit did not converge (Levenberg-Marquardt status " + std::to_string(int(status)) + ")";
    return f;
  }
  Eigen::VectorXd res(pts.size());
  r(p, res);
  Eigen::MatrixXd jac(pts.size(), 3);
  nd.df(p, jac);
  f.dof = int(pts.size()) - 3;
  f.chi2 = res.squaredNorm();
  const Eigen::MatrixXd jtj = jac.transpose() * jac;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(jtj);
  if (!lu.isInvertible()) {
    f.error = "the fit's parameters are not determined by these points (singular JᵀJ)";
    return f;
  }
  const double scale = f.dof > 0 ? std::max(1.0, f.chi2 / f.dof) : 1.0;
  const Eigen::MatrixXd cov = lu.inverse() * scale;
  f.theta1 = p[0];
  f.theta2 = p[1];
  f.a = std::exp(p[2]);
  f.theta1_err = std::sqrt(cov(0, 0));
  f.theta2_err = std::sqrt(cov(1, 1));
  f.a_err = f.a * std::sqrt(cov(2, 2));  // from the error of ln A
  f.ok = true;
  return f;
}

}  // namespace chute
