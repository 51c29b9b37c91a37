// The trajectories a tracking result holds: the tracked estimate and dead reckoning, one pose
// per tracked pose.
#pragma once

#include "rfidslam/core/trajectory.hpp"
#include "rfidslam/tracking/tracker.hpp"

namespace rfidslam::tracking {

/// The tracker's estimate of each pose.
Trajectory tracked_trajectory(const TrackResult& result);

/// The odometry (and IMU) alone, integrated from the same start.
Trajectory dead_reckoning_trajectory(const TrackResult& result);

}  // namespace rfidslam::tracking
