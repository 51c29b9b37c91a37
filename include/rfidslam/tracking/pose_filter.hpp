// Kalman-filter pose tracking of Kleiner et al. (IROS 2006, Sec. IV): odometry prediction
// (Eq. 1-2), fusion with scan-match poses (Eq. 3-4), and the covariance accumulated since the
// last RFID tag (the filter "reset at every tag").
//
// Symbols: pose l = (x, y, theta) in the world frame, covariance Sigma_l in the additive world
// parameterisation (x, y, yaw), as everywhere in the project; odometry input u = (d, alpha),
// travelled distance and turn, with covariance Sigma_u.
//   Eq. 1: l_t = F(l_{t-1}, u) = (x + d cos(theta), y + d sin(theta), theta + alpha)
//   Eq. 2: Sigma_t = J_l Sigma_{t-1} J_l^T + J_u Sigma_u J_u^T
//   Eq. 3-4: Sigma' = (Sigma_l^-1 + Sigma_s^-1)^-1, l' = Sigma' (Sigma_l^-1 l + Sigma_s^-1 l_s)
#pragma once

#include "rfidslam/core/gaussian.hpp"
#include "rfidslam/core/pose2.hpp"
#include "rfidslam/core/types.hpp"

namespace rfidslam::tracking {

using Mat32 = Eigen::Matrix<double, 3, 2>;

/// Eq. 1 with its Jacobians J_l = dF/dl (3x3) and J_u = dF/du (3x2).
Vec3 motion_model(const Vec3& l, const Vec2& u, Mat3* J_l = nullptr, Mat32* J_u = nullptr);

/// Eq. 1-2: the pose after moving by u, with propagated covariance.
PoseWithCovariance predict(const PoseWithCovariance& prior, const Vec2& u, const Cov2& Sigma_u);

/// A general relative motion (e.g. between two odometry poses of a log) with its covariance in
/// the frame of the start pose: l_t = l_{t-1} * motion, covariance propagated to first order.
PoseWithCovariance predict(const PoseWithCovariance& prior, const Pose2& motion,
                           const Cov3& motion_cov);

/// Composition world <- anchor <- relative in the additive parameterisation:
/// l = (t_a + R(theta_a) t_r, theta_a + theta_r); J_a = dl/da, J_r = dl/dr.
Vec3 compose_additive(const Vec3& anchor, const Vec3& relative, Mat3* J_a = nullptr,
                      Mat3* J_r = nullptr);

/// Pose filter with an anchor: the estimate is anchor (+) delta, where the anchor is the pose
/// at the last map keyframe or tag passage and delta ~ N(delta, P) is the motion since.
/// Scan matches are measured against a map built around the anchor, so they are fused with
/// delta (Eq. 3-4 in the anchor frame) rather than with the global pose: the global covariance
/// then keeps growing with travelled distance, as the real error of an incremental tracker does.
/// The covariance since the last tag follows the same increments from zero at the tag.
class PoseFilter {
 public:
  /// Starts at `start` (covariance start.cov) with a tag reset at the start.
  explicit PoseFilter(const PoseWithCovariance& start = {});

  /// Eq. 1-2 on delta.
  void predict(const Vec2& u, const Cov2& Sigma_u);
  /// General relative motion on delta.
  void predict(const Pose2& motion, const Cov3& motion_cov);
  /// Eq. 3-4: fuses a world-frame pose measurement (scan match) whose uncertainty is relative
  /// to the anchor. Throws std::invalid_argument if the covariances are degenerate.
  void fuse_relative_to_anchor(const PoseWithCovariance& measurement);
  /// Replaces the motion since the anchor (e.g. by the fusion of the odometry since the anchor
  /// with a scan match, both in the anchor frame).
  void set_delta(const PoseWithCovariance& delta) { delta_ = delta; }
  /// Kalman update with an absolute world heading (e.g. a compass-referenced IMU) of variance
  /// `variance` [rad^2], measured on delta like the scan matches (anchor taken as exact).
  void fuse_yaw_relative_to_anchor(double yaw_world_rad, double variance);
  /// Makes the current estimate the new anchor (at a map keyframe).
  void rebase();
  /// Rebases and zeroes the covariance since the last tag (a tag was passed).
  void reset_tag();

  /// Current global estimate: pose and covariance since the start.
  PoseWithCovariance estimate() const;
  /// Covariance of (l - l_tag) accumulated since the last reset_tag(), world frame.
  Cov3 covariance_since_tag() const;
  const PoseWithCovariance& anchor() const { return anchor_; }
  /// Motion since the anchor, in the anchor frame, with its covariance.
  const PoseWithCovariance& delta() const { return delta_; }

 private:
  PoseWithCovariance anchor_;
  Cov3 anchor_since_tag_ = Cov3::Zero();
  PoseWithCovariance delta_;  // pose = motion since the anchor, cov = its covariance
};

}  // namespace rfidslam::tracking
