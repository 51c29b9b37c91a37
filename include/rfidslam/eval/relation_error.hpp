// The relation-based metric of Kümmerle et al., "On measuring the accuracy of SLAM algorithms"
// (Autonomous Robots 2009): for relations delta*_ij = (t_i, t_j, true relative pose), the
// estimate's relative pose delta_ij = x_i^-1 x_j is compared through delta*_ij^-1 delta_ij;
// translational [m] and rotational [deg] parts are summarised. No global alignment is needed.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "rfidslam/eval/error_stats.hpp"
#include "rfidslam/eval/trajectory.hpp"

namespace rfidslam::eval {

/// The true pose at t2_s expressed in the frame of the true pose at t1_s.
struct Relation {
  double t1_s = 0.0;
  double t2_s = 0.0;
  Pose2 T_1_2;
};

/// Relations of ground truth between t and t + delta_s, for t = t_first, t_first + stride_s, ...
/// while t + delta_s is covered. Throws std::invalid_argument for non-positive delta or stride.
std::vector<Relation> relations_from_truth(const Trajectory& truth,
                                           double delta_s,
                                           double stride_s);

struct RelationErrorResult {
  ErrorStats translation_m;
  ErrorStats rotation_deg;
  std::size_t used = 0;
  std::size_t skipped = 0;  ///< relations with an end the estimate could not be interpolated at
};

/// The metric for an estimated trajectory. Throws std::invalid_argument if it is unsorted.
RelationErrorResult relation_error(const Trajectory& estimate,
                                   const std::vector<Relation>& relations,
                                   double max_gap_s = std::numeric_limits<double>::infinity());

}  // namespace rfidslam::eval
