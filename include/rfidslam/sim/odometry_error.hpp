// Measures of how far dead-reckoned odometry strays from ground truth: relative error per
// metre travelled (how the Intel robot's 0.11 m and 5 deg per metre are stated) and the mean
// residual position error after a rigid alignment (how Vorst 2010 states its 1.27 m).
#pragma once

#include <vector>

#include "rfidslam/core/run_data.hpp"

namespace rfidslam::sim {

/// Relative-motion error over consecutive segments of about segment_m of true travel.
struct OdometryDrift {
  double translation_per_m = 0.0;  ///< mean |t_est - t_true| / length [m/m]
  double rotation_per_m = 0.0;     ///< mean |yaw_est - yaw_true| / length [rad/m]
  int segments = 0;
};

/// truth and odometry are matched by index (same length, same times). Throws
/// std::invalid_argument when they differ in length.
OdometryDrift odometry_drift(const std::vector<StampedPose>& truth,
                             const std::vector<StampedPose>& odometry,
                             double segment_m = 1.0);

/// Mean Euclidean position error after the least-squares rigid 2D alignment of odometry onto
/// truth (matched by index).
double aligned_mean_error(const std::vector<StampedPose>& truth,
                          const std::vector<StampedPose>& odometry);

/// The truth poses of a run as StampedPoses.
std::vector<StampedPose> truth_poses(const Run& run);

}  // namespace rfidslam::sim
