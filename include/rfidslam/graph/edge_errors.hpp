// Residuals and analytic Jacobians of the three edge types, in g2o's convention, and the
// objective chi2 = sum e^T Omega e (no 1/2).
//
// Parametrisation (as g2o's VertexSE2 and Ceres' pose_graph_2d): a pose is the vector
// (x, y, yaw) and an update adds to it, yaw then wrapped. Jacobians are d e / d(x, y, yaw).
//   SE2-SE2:  e = t2v(Z^-1 (X_i^-1 X_j)),  e_t = R_z^T (R_i^T (t_j - t_i) - t_z),
//             e_yaw = wrap(yaw_j - yaw_i - yaw_z)
//   SE2-XY:   e = R_i^T (p - t_i) - z
//   XY-XY:    e = (p_j - p_i) - z
#pragma once

#include "rfidslam/graph/pose_graph.hpp"

namespace rfidslam::graph {

using Mat32 = Eigen::Matrix<double, 3, 2>;
using Mat23 = Eigen::Matrix<double, 2, 3>;

/// Error of a relative-pose edge between poses X_i, X_j. J_e_i, J_e_j: 3x3 Jacobians.
Vec3 pose_edge_error(const Pose2& X_i, const Pose2& X_j, const Pose2& Z, Mat3* J_e_i = nullptr,
                     Mat3* J_e_j = nullptr);

/// The same, with Rt_z = Z.rotation().transpose() given (constant per edge: the optimiser
/// computes it once instead of once per linearisation).
Vec3 pose_edge_error(const Pose2& X_i, const Pose2& X_j, const Pose2& Z, const Mat2& Rt_z,
                     Mat3* J_e_i, Mat3* J_e_j);

/// Error of a point observed from a pose. J_e_x: 2x3 (pose), J_e_p: 2x2 (point).
Vec2 pose_point_edge_error(const Pose2& X, const Vec2& p, const Vec2& z, Mat23* J_e_x = nullptr,
                           Mat2* J_e_p = nullptr);

/// Error of a displacement between points (the Jacobians are -I and I).
inline Vec2 point_edge_error(const Vec2& p_i, const Vec2& p_j, const Vec2& z) {
  return (p_j - p_i) - z;
}

/// chi2 of one edge of each kind at the graph's current estimate.
double edge_chi2(const PoseGraph& graph, const PoseEdge& e);
double edge_chi2(const PoseGraph& graph, const PosePointEdge& e);
double edge_chi2(const PoseGraph& graph, const PointEdge& e);

/// g2o's objective at the current estimate: sum over all edges of e^T Omega e.
double chi2(const PoseGraph& graph);

}  // namespace rfidslam::graph
