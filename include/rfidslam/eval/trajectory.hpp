// Association of an estimated trajectory with ground truth by time.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "rfidslam/core/pose2.hpp"
#include "rfidslam/core/run_data.hpp"
#include "rfidslam/core/trajectory.hpp"

namespace rfidslam::eval {

// Trajectory, to_trajectory, require_sorted and interpolate live in core (core/trajectory.hpp).
using rfidslam::interpolate;
using rfidslam::require_sorted;
using rfidslam::to_trajectory;
using rfidslam::Trajectory;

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
