#include "rfidslam/eval/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rfidslam::eval {

Association associate(const Trajectory& estimate, const Trajectory& truth, double max_gap_s) {
  require_sorted(estimate, "associate: estimate");
  require_sorted(truth, "associate: truth");
  Association out;
  out.pairs.reserve(estimate.size());
  for (const StampedPose& e : estimate) {
    const std::optional<Pose2> true_pose = interpolate(truth, e.t_s, max_gap_s);
    if (true_pose) {
      out.pairs.push_back({e.t_s, e.pose, *true_pose});
    } else {
      ++out.skipped;
    }
  }
  return out;
}

}  // namespace rfidslam::eval
