// Robust kernels rho(s) on an edge's chi2 s = e^T Omega e, as in g2o: the edge's cost is
// rho(s) and iteratively reweighted least squares scales its information by rho'(s).
//   Huber(d):  rho = s for s <= d^2, else 2 d sqrt(s) - d^2
//   Cauchy(d): rho = d^2 log(1 + s / d^2)
//   DCS(phi):  dynamic covariance scaling (Agarwal et al., ICRA 2013): weight
//              w = min(1, 2 phi / (phi + s))^2, whose integral is rho = s for s <= phi, else
//              phi (3 s - phi) / (s + phi). Robust against false loop closures.
//   Geman-McClure(d): rho = d s / (d + s), weight (d / (d + s))^2 (d on chi2).
//   GNC(c2):    graduated non-convexity with Geman-McClure (Yang, Antonante, Tzoumas, Carlone,
//               RA-L 2020): optimize() first solves least squares, then a sequence of
//               Geman-McClure problems with d = mu c2, mu from 2 max(chi2_e) / c2 down to 1
//               (divided by 1.4 per stage), each started from the last. c2 is the largest
//               chi2 an inlier may have (e.g. 11.34, chi-square 3 dof at 99 %). The kernel of the
//               last stage (Geman-McClure with d = c2) is what evaluate_kernel returns for it.
//               optimize() also runs DCS (phi 1) from the initial estimate and keeps the result
//               with the lower final objective: GNC needs least squares to land near the
//               solution, DCS needs a good start (docs/graph.md).
#pragma once

#include <string>

namespace rfidslam::graph {

enum class RobustKernelType { kNone, kHuber, kCauchy, kDcs, kGemanMcClure, kGnc };

struct RobustKernel {
  RobustKernelType type = RobustKernelType::kNone;
  double delta = 1.0;  ///< Huber/Cauchy width d (on sqrt(chi2)); DCS phi, Geman-McClure d, GNC c2 (on chi2)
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

/// True for an edge the kernel applies to: every edge, except sequential pose edges (i -> i+1)
/// when odometry_exempt.
bool kernel_applies(const RobustKernel& kernel, bool sequential_pose_edge);

/// Parses "none", "huber", "cauchy", "dcs", "gm", "gnc"; throws std::invalid_argument otherwise.
RobustKernelType parse_robust_kernel(const std::string& name);
const char* to_string(RobustKernelType type);

}  // namespace rfidslam::graph
