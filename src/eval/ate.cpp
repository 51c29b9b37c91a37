#include "rfidslam/eval/ate.hpp"

#include <cmath>
#include <stdexcept>

namespace rfidslam::eval {
namespace {

Pose2 alignment_of(std::span<const Vec2> estimate,
                   std::span<const Vec2> truth,
                   AlignmentMode mode) {
  if (mode == AlignmentMode::kNone || estimate.empty()) return Pose2::identity();
  return align_rigid(estimate, truth);
}

}  // namespace

AteResult absolute_trajectory_error(std::span<const PosePair> pairs, AlignmentMode alignment) {
  std::vector<Vec2> estimate;
  std::vector<Vec2> truth;
  estimate.reserve(pairs.size());
  truth.reserve(pairs.size());
  for (const PosePair& p : pairs) {
    estimate.push_back(p.estimate.translation());
    truth.push_back(p.truth.translation());
  }
  AteResult result;
  result.T_truth_estimate = alignment_of(estimate, truth, alignment);
  std::vector<double> heading_deg;
  heading_deg.reserve(pairs.size());
  for (const PosePair& p : pairs) {
    const Pose2 aligned = result.T_truth_estimate * p.estimate;
    result.position_errors_m.push_back((p.truth.translation() - aligned.translation()).norm());
    heading_deg.push_back(rad_to_deg(std::abs(wrap_angle(p.truth.yaw() - aligned.yaw()))));
  }
  result.position_m = error_stats(result.position_errors_m);
  result.heading_deg = error_stats(heading_deg);
  return result;
}

AteResult absolute_trajectory_error(const Trajectory& estimate,
                                    const Trajectory& truth,
                                    const AteConfig& config) {
  const Association association = associate(estimate, truth, config.max_gap_s);
  AteResult result = absolute_trajectory_error(association.pairs, config.alignment);
  result.skipped = association.skipped;
  return result;
}

PointSetErrorResult point_set_error(std::span<const Vec2> estimate,
                                    std::span<const Vec2> truth,
                                    AlignmentMode alignment) {
  if (estimate.size() != truth.size()) {
    throw std::invalid_argument("point_set_error: estimate and truth differ in length");
  }
  PointSetErrorResult result;
  result.T_truth_estimate = alignment_of(estimate, truth, alignment);
  std::vector<double> errors;
  errors.reserve(estimate.size());
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    errors.push_back((truth[i] - result.T_truth_estimate.act(estimate[i])).norm());
  }
  result.position_m = error_stats(errors);
  return result;
}

}  // namespace rfidslam::eval
