#include "rfidslam/tracking/pose_filter.hpp"

#include <cmath>

namespace rfidslam::tracking {
namespace {

Mat3 rotation3(double yaw) {
  Mat3 R = Mat3::Identity();
  R.topLeftCorner<2, 2>() = Pose2(0.0, 0.0, yaw).rotation();
  return R;
}

// The anchor-frame form of a world-frame pose measurement: delta_s = anchor^-1 * l_s, with
// covariance rotated into the anchor frame (the anchor is taken as exact).
PoseWithCovariance to_anchor_frame(const Pose2& anchor, const PoseWithCovariance& world) {
  const Mat3 R = rotation3(anchor.yaw());
  Cov3 cov = R.transpose() * world.cov * R;
  symmetrize(cov);
  return {anchor.between(world.pose), cov};
}

}  // namespace

Vec3 motion_model(const Vec3& l, const Vec2& u, Mat3* J_l, Mat32* J_u) {
  const double c = std::cos(l.z());
  const double s = std::sin(l.z());
  const double d = u.x();
  if (J_l != nullptr) {
    *J_l << 1.0, 0.0, -d * s,  //
        0.0, 1.0, d * c,       //
        0.0, 0.0, 1.0;
  }
  if (J_u != nullptr) {
    *J_u << c, 0.0,  //
        s, 0.0,      //
        0.0, 1.0;
  }
  return {l.x() + d * c, l.y() + d * s, wrap_angle(l.z() + u.y())};  // Eq. 1
}

PoseWithCovariance predict(const PoseWithCovariance& prior, const Vec2& u, const Cov2& Sigma_u) {
  Mat3 J_l;
  Mat32 J_u;
  const Vec3 l = motion_model(prior.pose.vector(), u, &J_l, &J_u);
  Cov3 cov = J_l * prior.cov * J_l.transpose() + J_u * Sigma_u * J_u.transpose();  // Eq. 2
  symmetrize(cov);
  return {Pose2::from_vector(l), cov};
}

Vec3 compose_additive(const Vec3& anchor, const Vec3& relative, Mat3* J_a, Mat3* J_r) {
  const double c = std::cos(anchor.z());
  const double s = std::sin(anchor.z());
  const double rx = relative.x();
  const double ry = relative.y();
  if (J_a != nullptr) {
    *J_a << 1.0, 0.0, -s * rx - c * ry,  //
        0.0, 1.0, c * rx - s * ry,       //
        0.0, 0.0, 1.0;
  }
  if (J_r != nullptr) *J_r = rotation3(anchor.z());
  return {anchor.x() + c * rx - s * ry, anchor.y() + s * rx + c * ry,
          wrap_angle(anchor.z() + relative.z())};
}

PoseWithCovariance predict(const PoseWithCovariance& prior, const Pose2& motion,
                           const Cov3& motion_cov) {
  Mat3 J_a;
  Mat3 J_r;
  const Vec3 l = compose_additive(prior.pose.vector(), motion.vector(), &J_a, &J_r);
  Cov3 cov = J_a * prior.cov * J_a.transpose() + J_r * motion_cov * J_r.transpose();
  symmetrize(cov);
  return {Pose2::from_vector(l), cov};
}

PoseFilter::PoseFilter(const PoseWithCovariance& start) : anchor_(start) {}

void PoseFilter::predict(const Vec2& u, const Cov2& Sigma_u) {
  delta_ = tracking::predict(delta_, u, Sigma_u);
}

void PoseFilter::predict(const Pose2& motion, const Cov3& motion_cov) {
  delta_ = tracking::predict(delta_, motion, motion_cov);
}

void PoseFilter::fuse_relative_to_anchor(const PoseWithCovariance& measurement) {
  delta_ = fuse(delta_, to_anchor_frame(anchor_.pose, measurement));  // Eq. 3-4
}

void PoseFilter::fuse_yaw_relative_to_anchor(double yaw_world_rad, double variance) {
  const Cov3& P = delta_.cov;
  const double S = P(2, 2) + variance;  // innovation variance, H = [0 0 1]
  if (!(S > 0.0) || !std::isfinite(S)) return;
  const double innovation = wrap_angle(yaw_world_rad - anchor_.pose.yaw() - delta_.pose.yaw());
  const Vec3 K = P.col(2) / S;
  const Vec3 x = delta_.pose.vector() + K * innovation;
  Cov3 cov = P - K * P.row(2);
  symmetrize(cov);
  delta_ = {Pose2(x.x(), x.y(), wrap_angle(x.z())), cov};
}

PoseWithCovariance PoseFilter::estimate() const {
  Mat3 J_a;
  Mat3 J_r;
  const Vec3 l = compose_additive(anchor_.pose.vector(), delta_.pose.vector(), &J_a, &J_r);
  Cov3 cov = J_a * anchor_.cov * J_a.transpose() + J_r * delta_.cov * J_r.transpose();
  symmetrize(cov);
  return {Pose2::from_vector(l), cov};
}

Cov3 PoseFilter::covariance_since_tag() const {
  Mat3 J_a;
  Mat3 J_r;
  compose_additive(anchor_.pose.vector(), delta_.pose.vector(), &J_a, &J_r);
  Cov3 cov = J_a * anchor_since_tag_ * J_a.transpose() + J_r * delta_.cov * J_r.transpose();
  symmetrize(cov);
  return cov;
}

void PoseFilter::rebase() {
  const Cov3 since_tag = covariance_since_tag();
  anchor_ = estimate();
  anchor_since_tag_ = since_tag;
  delta_ = {};
}

void PoseFilter::reset_tag() {
  rebase();
  anchor_since_tag_ = Cov3::Zero();
}

}  // namespace rfidslam::tracking
