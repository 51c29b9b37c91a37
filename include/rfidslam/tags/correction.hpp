// Correction of a tracked trajectory from optimised tag passages (Kleiner et al. 2006, Sec. IV:
// "poses between tags are corrected from the optimised tags").
//
// Interpolation: a tracked pose at time t between passages a and b (t_a <= t <= t_b) is moved
// rigidly with each end, from_a = X_a' X_a^-1 X(t) and from_b = X_b' X_b^-1 X(t) (X tracked,
// X' corrected), and the two are blended on SE(2) by the share s of the distance travelled
// from a to b: X'(t) = from_a exp(s log(from_a^-1 from_b)). Both ends are met exactly; with
// pure translations (the linear variant) this is the linear blend of the two corrections,
// distributing the loop-closing correction in proportion to the travelled distance, as the
// odometry error grows. Before the first and after the last passage the rigid move of that
// passage applies. Passages at equal times: the later one wins.
#pragma once

#include <vector>

#include "rfidslam/core/pose2.hpp"
#include "rfidslam/core/run_data.hpp"

namespace rfidslam::tags {

/// A passage time with the tracked and the corrected robot pose at it.
struct PoseCorrection {
  double t_s = 0.0;
  Pose2 tracked;
  Pose2 corrected;
};

/// Corrects every sample of `tracked` (sorted by time) from the corrections (sorted by time).
/// Returns `tracked` unchanged when there are no corrections.
std::vector<StampedPose> correct_trajectory(const std::vector<StampedPose>& tracked,
                                            const std::vector<PoseCorrection>& corrections);

}  // namespace rfidslam::tags
