// Errors of a fingerprint-SLAM result against ground truth (see fingerprint_evaluation.hpp).
#include "rfidslam/experiments/fingerprint_evaluation.hpp"

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include "rfidslam/core/trajectory.hpp"
#include "rfidslam/eval/ate.hpp"

namespace rfidslam::experiments {
using fingerprints::FingerprintSlamResult;
using fingerprints::LoopClosure;
using fingerprints::TagEstimate;

namespace {

Trajectory stamped(const std::vector<double>& t_s, const std::vector<Pose2>& poses) {
  Trajectory out;
  out.reserve(poses.size());
  for (std::size_t k = 0; k < poses.size(); ++k) out.push_back({t_s[k], poses[k]});
  return out;
}

Pose2 truth_at(const Trajectory& truth, double t_s) {
  const std::optional<Pose2> p = interpolate(truth, t_s);
  if (!p) {
    throw std::invalid_argument("no ground truth at an inquiry (t = " + std::to_string(t_s) +
                                " s)");
  }
  return *p;
}

std::vector<LoopClosureError> loop_errors(const FingerprintSlamResult& r, const Trajectory& truth,
                                          double false_loop_m) {
  std::vector<LoopClosureError> out;
  for (const LoopClosure& loop : r.loop_closures) {
    const Pose2 a = truth_at(truth, r.times_s[loop.candidate.i]);
    const Pose2 b = truth_at(truth, r.times_s[loop.candidate.j]);
    LoopClosureError e{.candidate = loop.candidate,
                       .translation_m = (a.translation() - b.translation()).norm(),
                       .rotation_rad = std::abs(wrap_angle(a.yaw() - b.yaw()))};
    e.is_false = e.translation_m > false_loop_m;
    out.push_back(e);
  }
  return out;
}

eval::ErrorStats tag_errors(const std::vector<TagEstimate>& tags, const Run& run,
                            const Pose2& T_truth_estimate, std::size_t& mapped) {
  std::map<TagId, Vec2> truth;
  for (const TagTruth& t : run.tag_truth) truth[t.tag] = t.position;
  std::vector<double> errors;
  for (const TagEstimate& t : tags) {
    const auto it = truth.find(t.tag);
    if (it != truth.end()) errors.push_back((T_truth_estimate.act(t.position) - it->second).norm());
  }
  mapped = errors.size();
  return eval::error_stats(errors);
}

}  // namespace

std::vector<Pose2> truth_at_inquiries(const Run& run) {
  const Trajectory truth = to_trajectory(run.truth);
  std::vector<Pose2> out;
  out.reserve(run.uhf_inquiries.size());
  for (const UhfInquiry& q : run.uhf_inquiries) out.push_back(truth_at(truth, q.t_s));
  return out;
}

FingerprintMetrics evaluate_against_truth(const FingerprintSlamResult& result, const Run& run,
                                          const std::vector<TagEstimate>& tags,
                                          double false_loop_m) {
  if (run.truth.empty()) throw std::invalid_argument("evaluate_against_truth: run has no truth");
  const Trajectory truth = to_trajectory(run.truth);
  FingerprintMetrics m;
  const eval::AteResult est = eval::absolute_trajectory_error(stamped(result.times_s, result.estimate), truth);
  const eval::AteResult odo = eval::absolute_trajectory_error(stamped(result.times_s, result.odometry), truth);
  m.estimate_m = est.position_m;
  m.estimate_heading_deg = est.heading_deg;
  m.odometry_m = odo.position_m;
  m.T_truth_estimate = est.T_truth_estimate;
  m.T_truth_odometry = odo.T_truth_estimate;
  m.loops = loop_errors(result, truth, false_loop_m);
  for (const LoopClosureError& e : m.loops) {
    m.false_loops += e.is_false;
    m.loop_translation_mean_m += e.translation_m / double(m.loops.size());
    m.loop_rotation_mean_deg += rad_to_deg(e.rotation_rad) / double(m.loops.size());
  }
  m.tags_m = tag_errors(tags, run, est.T_truth_estimate, m.tags_mapped);
  return m;
}

}  // namespace rfidslam::experiments
