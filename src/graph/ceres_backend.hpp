// The Ceres back end of optimize() (private to the graph module): the same objective as the
// native solvers, sum rho(e^T Omega e), with residuals U e where U = llt(Omega).matrixU(), so
// that |U e|^2 = e^T U^T U e = e^T Omega e (not matrixL(), the bug of Ceres' own example).
#pragma once

#include <Eigen/Cholesky>

#include "rfidslam/graph/optimizer.hpp"

namespace rfidslam::graph::detail {

/// Optimises with Ceres; result.gauge must already be chosen and anchored.
void optimize_ceres(PoseGraph& graph, const OptimizerConfig& config, OptimizeResult& result);

/// Square-root information U with U^T U = Omega.
template <typename Matrix>
Matrix sqrt_information(const Matrix& information) {
  return information.llt().matrixU();
}

}  // namespace rfidslam::graph::detail
