#include "rfidslam/tracking/track_trajectories.hpp"

namespace rfidslam::tracking {

Trajectory tracked_trajectory(const TrackResult& result) {
  Trajectory out;
  for (const TrackedPose& p : result.poses) out.push_back({p.t_s, p.estimate.pose});
  return out;
}

Trajectory dead_reckoning_trajectory(const TrackResult& result) {
  Trajectory out;
  for (const TrackedPose& p : result.poses) out.push_back({p.t_s, p.dead_reckoning});
  return out;
}

}  // namespace rfidslam::tracking
