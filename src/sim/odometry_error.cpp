// Odometry drift per metre and aligned residual error.
#include "rfidslam/sim/odometry_error.hpp"

#include <cmath>
#include <stdexcept>

namespace rfidslam::sim {

namespace {

void require_same_length(const std::vector<StampedPose>& a, const std::vector<StampedPose>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("odometry error: streams differ in length");
}

// T_truth_estimate minimising sum |truth_i - T estimate_i|^2 (closed form, no scale).
Pose2 align(const std::vector<StampedPose>& truth, const std::vector<StampedPose>& estimate) {
  Vec2 mean_t = Vec2::Zero();
  Vec2 mean_e = Vec2::Zero();
  for (std::size_t i = 0; i < truth.size(); ++i) {
    mean_t += truth[i].pose.translation();
    mean_e += estimate[i].pose.translation();
  }
  mean_t /= static_cast<double>(truth.size());
  mean_e /= static_cast<double>(truth.size());
  double s_cos = 0.0;
  double s_sin = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const Vec2 a = estimate[i].pose.translation() - mean_e;
    const Vec2 b = truth[i].pose.translation() - mean_t;
    s_cos += a.dot(b);
    s_sin += a.x() * b.y() - a.y() * b.x();
  }
  const double yaw = std::atan2(s_sin, s_cos);
  const Pose2 rotation(0.0, 0.0, yaw);
  return Pose2(mean_t - rotation * mean_e, yaw);
}

}  // namespace

OdometryDrift odometry_drift(const std::vector<StampedPose>& truth,
                             const std::vector<StampedPose>& odometry,
                             double segment_m) {
  require_same_length(truth, odometry);
  OdometryDrift drift;
  double sum_t = 0.0;
  double sum_r = 0.0;
  std::size_t start = 0;
  double length = 0.0;
  for (std::size_t i = 1; i < truth.size(); ++i) {
    length += (truth[i].pose.translation() - truth[i - 1].pose.translation()).norm();
    if (length < segment_m) continue;
    const Pose2 rel_true = truth[start].pose.between(truth[i].pose);
    const Pose2 rel_odom = odometry[start].pose.between(odometry[i].pose);
    sum_t += (rel_odom.translation() - rel_true.translation()).norm() / length;
    sum_r += std::abs(wrap_angle(rel_odom.yaw() - rel_true.yaw())) / length;
    ++drift.segments;
    start = i;
    length = 0.0;
  }
  if (drift.segments > 0) {
    drift.translation_per_m = sum_t / drift.segments;
    drift.rotation_per_m = sum_r / drift.segments;
  }
  return drift;
}

double aligned_mean_error(const std::vector<StampedPose>& truth,
                          const std::vector<StampedPose>& odometry) {
  require_same_length(truth, odometry);
  if (truth.empty()) return 0.0;
  const Pose2 T = align(truth, odometry);
  double sum = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    sum += (truth[i].pose.translation() - T * odometry[i].pose.translation()).norm();
  }
  return sum / static_cast<double>(truth.size());
}

std::vector<StampedPose> truth_poses(const Run& run) {
  std::vector<StampedPose> poses;
  poses.reserve(run.truth.size());
  for (const TruthState& s : run.truth) poses.push_back({s.t_s, s.pose});
  return poses;
}

}  // namespace rfidslam::sim
