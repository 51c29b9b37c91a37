// Robust kernels rho(s) on an edge's chi2 s = e^T Omega e, as in g2o: the edge's cost is
// rho(s) and iteratively reweighted least squares scales its information by rho'(s).
//   Huber(d):  rho = s for s <= d^2, else 2 d sqrt(s) - d^2
//   Cauchy(d): rho = d^2 log(1 + s / d^2)
//   DCS(phi):  dynamic covariance scaling (Agarwal et al., ICRA 2013): weight
//              w = min(1, 2 phi / (phi + s))^2, whose integral is rho = s for s <= phi, else
//              phi (3 s - phi) / (s + phi). Robust against false loop closures.
#pragma once

#include <string>

namespace rfidslam::graph {

enum class RobustKernelType { kNone, kHuber, kCauchy, kDcs };

struct RobustKernel {
  RobustKernelType type = RobustKernelType::kNone;
  double delta = 1.0;  ///< Huber/Cauchy width d (on sqrt(chi2)), or DCS phi (on chi2)
  /// Leave sequential edges (pose id j = i + 1, i.e. odometry) unrobustified, as the switchable
  /// constraint and DCS papers do; only loop closures get the kernel.
  bool odometry_exempt = false;
};

/// rho(s) and its derivative rho'(s) at s = chi2 >= 0.
struct KernelValue {
  double rho = 0.0;
  double weight = 1.0;  ///< rho'(s)
};
KernelValue evaluate_kernel(const RobustKernel& kernel, double chi2);

/// Parses "none", "huber", "cauchy", "dcs"; throws std::invalid_argument otherwise.
RobustKernelType parse_robust_kernel(const std::string& name);
const char* to_string(RobustKernelType type);

}  // namespace rfidslam::graph
