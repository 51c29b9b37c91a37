// TagPassage: the robot passed over an HF tag (its reader detected it), with the tracked pose
// at that moment and the covariance the Kalman filter accumulated since the previous passage
// (the filter is reset at every tag, Kleiner et al. 2006 Sec. IV).
#pragma once

#include <vector>

#include "rfidslam/core/gaussian.hpp"
#include "rfidslam/core/ids.hpp"

namespace rfidslam::tags {

struct TagPassage {
  TagId tag;
  double t_s = 0.0;
  PoseWithCovariance pose;  ///< tracked pose of the robot (world frame, additive x, y, yaw)
  /// Covariance of (pose - previous passage's pose), world frame, accumulated since the
  /// previous passage; zero at the first passage.
  Cov3 cov_since_previous = Cov3::Zero();
};

using TagPassages = std::vector<TagPassage>;

}  // namespace rfidslam::tags
