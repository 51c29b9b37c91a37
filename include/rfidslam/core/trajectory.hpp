// Trajectories as time-stamped poses, and interpolation of a pose at a time (linear in
// position, yaw along the shorter arc). Used by estimators (map building at scan times) and by
// evaluation (association with ground truth).
#pragma once

#include <limits>
#include <optional>
#include <vector>

#include "rfidslam/core/pose2.hpp"
#include "rfidslam/core/run_data.hpp"

namespace rfidslam {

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

}  // namespace rfidslam
