// Trajectories as time-stamped poses: interpolation at a time (linear in position, yaw along
// the shorter arc) and association of an estimate with ground truth by time.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "rfidslam/core/pose2.hpp"
#include "rfidslam/core/run_data.hpp"

namespace rfidslam::eval {

/// Poses sorted by non-decreasing time.
using Trajectory = std::vector<StampedPose>;

/// The poses of a ground-truth stream.
Trajectory to_trajectory(const std::vector<TruthState>& truth);

/// Throws std::invalid_argument if times are not finite or decrease.
void require_sorted(const Trajectory& trajectory, const char* what);

/// The pose at time t_s, interpolated between the two samples around it: nullopt before the
/// first or after the last sample, or when those two samples lie more than max_gap_s apart.
std::optional<Pose2> interpolate(const Trajectory& trajectory,
                                 double t_s,
                                 double max_gap_s = std::numeric_limits<double>::infinity());

/// An estimated pose and the true pose at the same time.
struct PosePair {
  double t_s = 0.0;
  Pose2 estimate;
  Pose2 truth;
};

/// Every estimate sample paired with the truth interpolated at its time.
struct Association {
  std::vector<PosePair> pairs;
  std::size_t skipped = 0;  ///< estimate samples where the truth could not be interpolated
};

/// Pairs each estimate sample with truth interpolated at its time (samples where that fails
/// are counted in `skipped`). Throws std::invalid_argument if either is unsorted.
Association associate(const Trajectory& estimate,
                      const Trajectory& truth,
                      double max_gap_s = std::numeric_limits<double>::infinity());

}  // namespace rfidslam::eval
