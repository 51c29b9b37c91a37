#include "rfidslam/graph/edge_errors.hpp"

namespace rfidslam::graph {
namespace {

// d R(yaw)^T / d yaw applied to v: R^T = [c s; -s c] -> [-s c; -c -s] v.
Vec2 rotation_transpose_derivative_times(double yaw, const Vec2& v) {
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  return {-s * v.x() + c * v.y(), -c * v.x() - s * v.y()};
}

}  // namespace

Vec3 pose_edge_error(const Pose2& X_i, const Pose2& X_j, const Pose2& Z, Mat3* J_e_i,
                     Mat3* J_e_j) {
  return pose_edge_error(X_i, X_j, Z, Z.rotation().transpose(), J_e_i, J_e_j);
}

Vec3 pose_edge_error(const Pose2& X_i, const Pose2& X_j, const Pose2& Z, const Mat2& Rt_z,
                     Mat3* J_e_i, Mat3* J_e_j) {
  const double c = std::cos(X_i.yaw());
  const double s = std::sin(X_i.yaw());
  Mat2 Rt_i;
  Rt_i << c, s, -s, c;
  const Vec2 d = X_j.translation() - X_i.translation();
  const Vec2 t_ij = Rt_i * d;  // translation of X_i^-1 X_j
  Vec3 e;
  e.head<2>() = Rt_z * (t_ij - Z.translation());
  e.z() = wrap_angle(X_j.yaw() - X_i.yaw() - Z.yaw());
  if (J_e_i != nullptr || J_e_j != nullptr) {
    const Mat2 A = Rt_z * Rt_i;
    if (J_e_i != nullptr) {
      J_e_i->setZero();
      J_e_i->topLeftCorner<2, 2>() = -A;
      // d R_i^T / d yaw_i applied to d: [-s c; -c -s] d.
      J_e_i->block<2, 1>(0, 2) = Rt_z * Vec2(-s * d.x() + c * d.y(), -c * d.x() - s * d.y());
      (*J_e_i)(2, 2) = -1.0;
    }
    if (J_e_j != nullptr) {
      J_e_j->setZero();
      J_e_j->topLeftCorner<2, 2>() = A;
      (*J_e_j)(2, 2) = 1.0;
    }
  }
  return e;
}

Vec2 pose_point_edge_error(const Pose2& X, const Vec2& p, const Vec2& z, Mat23* J_e_x,
                           Mat2* J_e_p) {
  const Mat2 Rt = X.rotation().transpose();
  const Vec2 d = p - X.translation();
  if (J_e_x != nullptr) {
    J_e_x->leftCols<2>() = -Rt;
    J_e_x->col(2) = rotation_transpose_derivative_times(X.yaw(), d);
  }
  if (J_e_p != nullptr) *J_e_p = Rt;
  return Rt * d - z;
}

double edge_chi2(const PoseGraph& graph, const PoseEdge& e) {
  const Vec3 r = pose_edge_error(graph.pose(e.from).pose, graph.pose(e.to).pose, e.measurement);
  return r.dot(e.information * r);
}

double edge_chi2(const PoseGraph& graph, const PosePointEdge& e) {
  const Vec2 r =
      pose_point_edge_error(graph.pose(e.pose).pose, graph.point(e.point).position, e.measurement);
  return r.dot(e.information * r);
}

double edge_chi2(const PoseGraph& graph, const PointEdge& e) {
  const Vec2 r =
      point_edge_error(graph.point(e.from).position, graph.point(e.to).position, e.measurement);
  return r.dot(e.information * r);
}

double chi2(const PoseGraph& graph) {
  double sum = 0.0;
  for (const PoseEdge& e : graph.pose_edges()) sum += edge_chi2(graph, e);
  for (const PosePointEdge& e : graph.pose_point_edges()) sum += edge_chi2(graph, e);
  for (const PointEdge& e : graph.point_edges()) sum += edge_chi2(graph, e);
  return sum;
}

}  // namespace rfidslam::graph
