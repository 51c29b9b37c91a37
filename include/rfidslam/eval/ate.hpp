// Absolute trajectory error (ATE): the estimate is associated with ground truth by time,
// aligned rigidly, and compared pose by pose. Its position part is Vorst and Zell's "residual
// Cartesian error per node after alignment" (ICRA 2010, Sec. V). Also the same for point sets
// (tag maps): estimated and true positions of the same tags.
#pragma once

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "rfidslam/eval/alignment.hpp"
#include "rfidslam/eval/error_stats.hpp"
#include "rfidslam/eval/trajectory.hpp"

namespace rfidslam::eval {

struct AteConfig {
  AlignmentMode alignment = AlignmentMode::kRigid;
  double max_gap_s = std::numeric_limits<double>::infinity();  ///< see interpolate()
};

struct AteResult {
  ErrorStats position_m;                  ///< |p_truth - T p_estimate| per associated node [m]
  ErrorStats heading_deg;                 ///< |wrap(yaw_truth - yaw_aligned)| per node [deg]
  Pose2 T_truth_estimate;                 ///< the alignment applied (identity for kNone)
  std::vector<double> position_errors_m;  ///< per associated node, in estimate order
  std::size_t skipped = 0;                ///< estimate nodes without truth at their time
};

/// ATE of an estimate against ground truth. Throws std::invalid_argument if unsorted.
AteResult absolute_trajectory_error(const Trajectory& estimate,
                                    const Trajectory& truth,
                                    const AteConfig& config = {});

/// ATE of already associated pairs.
AteResult absolute_trajectory_error(std::span<const PosePair> pairs,
                                    AlignmentMode alignment = AlignmentMode::kRigid);

struct PointSetErrorResult {
  ErrorStats position_m;
  Pose2 T_truth_estimate;
};

/// Errors of estimated points against true points of the same index, after alignment.
/// Throws std::invalid_argument if the spans differ in length.
PointSetErrorResult point_set_error(std::span<const Vec2> estimate,
                                    std::span<const Vec2> truth,
                                    AlignmentMode alignment = AlignmentMode::kRigid);

}  // namespace rfidslam::eval
