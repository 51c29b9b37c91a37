#include "rfidslam/eval/relation_error.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>

namespace rfidslam::eval {

std::vector<Relation> relations_from_truth(const Trajectory& truth,
                                           double delta_s,
                                           double stride_s) {
  if (!(delta_s > 0.0) || !(stride_s > 0.0)) {
    throw std::invalid_argument("relations_from_truth: delta and stride must be positive");
  }
  require_sorted(truth, "relations_from_truth: truth");
  std::vector<Relation> relations;
  if (truth.empty()) return relations;
  const double t_first = truth.front().t_s;
  // Times as t_first + k * stride, not accumulated, so that rounding does not drift.
  for (std::size_t k = 0;; ++k) {
    const double t1 = t_first + static_cast<double>(k) * stride_s;
    const double t2 = t1 + delta_s;
    if (t2 > truth.back().t_s) break;
    const std::optional<Pose2> x1 = interpolate(truth, t1);
    const std::optional<Pose2> x2 = interpolate(truth, t2);
    if (x1 && x2) relations.push_back({t1, t2, x1->between(*x2)});
  }
  return relations;
}

RelationErrorResult relation_error(const Trajectory& estimate,
                                   const std::vector<Relation>& relations,
                                   double max_gap_s) {
  require_sorted(estimate, "relation_error: estimate");
  RelationErrorResult result;
  std::vector<double> translation_m;
  std::vector<double> rotation_deg;
  for (const Relation& r : relations) {
    const std::optional<Pose2> x1 = interpolate(estimate, r.t1_s, max_gap_s);
    const std::optional<Pose2> x2 = interpolate(estimate, r.t2_s, max_gap_s);
    if (!x1 || !x2) {
      ++result.skipped;
      continue;
    }
    // delta_ij (-) delta*_ij = delta*_ij^-1 * delta_ij (Kümmerle et al. 2009, Eq. 2).
    const Pose2 error = r.T_1_2.between(x1->between(*x2));
    translation_m.push_back(error.translation().norm());
    rotation_deg.push_back(rad_to_deg(std::abs(error.yaw())));
  }
  result.used = translation_m.size();
  result.translation_m = error_stats(translation_m);
  result.rotation_deg = error_stats(rotation_deg);
  return result;
}

}  // namespace rfidslam::eval
