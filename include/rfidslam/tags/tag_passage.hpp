// TagPassage: the robot passed over an HF tag, with the tracked pose at that moment and the
// covariance the Kalman filter accumulated since the previous passage (the filter is reset at
// every tag, Kleiner et al. 2006 Sec. IV). The tracker produces them (tracking/tracker.hpp);
// the tag graph consumes them.
#pragma once

#include <vector>

#include "rfidslam/tracking/tracker.hpp"

namespace rfidslam::tags {

using tracking::TagPassage;
using TagPassages = std::vector<TagPassage>;

}  // namespace rfidslam::tags
