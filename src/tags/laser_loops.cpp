#include "rfidslam/tags/laser_loops.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/core/trajectory.hpp"
#include "config_check.hpp"

namespace rfidslam::tags {
namespace {

// Tracked travel up to each scan pose.
std::vector<double> travelled(const std::vector<tracking::TrackedPose>& poses) {
  std::vector<double> d(poses.size(), 0.0);
  for (std::size_t k = 1; k < poses.size(); ++k) {
    d[k] = d[k - 1] + (poses[k].estimate.pose.translation() -
                       poses[k - 1].estimate.pose.translation()).norm();
  }
  return d;
}

// Scan poses every `spacing` m of travel after the first passage (the chain of the graph
// starts there).
std::vector<std::size_t> keyframe_candidates(const std::vector<tracking::TrackedPose>& poses,
                                             const std::vector<double>& travel,
                                             double first_passage_t, double spacing) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    if (poses[k].t_s <= first_passage_t) continue;
    if (out.empty() || travel[k] - travel[out.back()] >= spacing) out.push_back(k);
  }
  return out;
}

// The earlier visit's map in the frame of scan pose i: scans within map_span_m of travel,
// one per map_scan_spacing_m, placed by the tracked relative poses.
std::vector<Vec2> visit_map(const LaserLog& laser, const std::vector<double>& travel,
                            std::size_t i, const LaserLoopConfig& config) {
  std::vector<Vec2> points;
  const Pose2& pose_i = laser.poses[i].estimate.pose;
  std::size_t k = i;
  while (k > 0 && travel[i] - travel[k - 1] <= config.map_span_m) --k;
  double last = -1e300;
  for (; k < laser.poses.size() && travel[k] - travel[i] <= config.map_span_m; ++k) {
    if (travel[k] - last < config.map_scan_spacing_m && k != i) continue;
    last = travel[k];
    const Pose2 T_i_k = pose_i.between(laser.poses[k].estimate.pose);
    for (const Vec2& p : tracking::scan_points(laser.scans[k], laser.T_robot_laser,
                                               config.matcher).points) {
      points.push_back(T_i_k.act(p));
    }
  }
  return points;
}

// The match of scan j against the map of scan i's visit, from the corrected relative pose.
std::optional<tracking::ScanMatch> match_revisit(const LaserLog& laser,
                                                 const std::vector<double>& travel,
                                                 std::size_t i, std::size_t j,
                                                 const Pose2& guess,
                                                 const LaserLoopConfig& config) {
  const tracking::ScanMatcherConfig& mc = config.matcher;
  const std::vector<Vec2> map = visit_map(laser, travel, i, config);
  if (map.size() < mc.min_points) return std::nullopt;
  const tracking::LikelihoodField field(map, mc.resolution_m, mc.likelihood_sigma_m,
                                        tracking::field_margin_m(mc), mc.coarse_factor);
  const tracking::ScanPoints scan = tracking::scan_points(laser.scans[j], laser.T_robot_laser, mc);
  if (scan.far_fraction() > mc.max_far_fraction) return std::nullopt;
  std::vector<Vec2> near =
      scan.points_within(scan.range_limit_m - mc.match_range_margin_m, laser.T_robot_laser);
  if (near.size() < mc.min_points) near = scan.points;
  return tracking::match_scan(field, near, guess, mc);
}

// The edge covariance: the match's, at least the configured floor in every direction.
Cov3 edge_covariance(const Cov3& match_cov, const LaserLoopConfig& config) {
  const Vec3 floor(config.edge_sigma_m, config.edge_sigma_m, config.edge_sigma_yaw_rad);
  return tracking::covering(match_cov, floor.cwiseAbs2().asDiagonal());
}

// Keyframes in time order (they were added as the loops found them), the loops renumbered.
void sort_by_time(LaserLoopResult& r) {
  std::vector<std::size_t> order(r.keyframes.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return r.keyframes[a].t_s < r.keyframes[b].t_s;
  });
  std::vector<std::size_t> rank(order.size());
  std::vector<LoopKeyframe> sorted;
  for (std::size_t k = 0; k < order.size(); ++k) {
    rank[order[k]] = k;
    sorted.push_back(r.keyframes[order[k]]);
  }
  r.keyframes = std::move(sorted);
  for (LaserLoop& loop : r.loops) {
    loop.from = rank[loop.from];
    loop.to = rank[loop.to];
  }
}

}  // namespace

void LaserLoopConfig::validate() const {
  std::string errors;
  require_positive(node_spacing_m, "node_spacing_m", errors);
  require_positive(revisit_radius_m, "revisit_radius_m", errors);
  require_positive(min_travel_m, "min_travel_m", errors);
  require_positive(map_span_m, "map_span_m", errors);
  require_positive(map_scan_spacing_m, "map_scan_spacing_m", errors);
  require_positive(gate_chi2, "gate_chi2", errors);
  require_positive(estimate_sigma_m, "estimate_sigma_m", errors);
  require_positive(estimate_sigma_yaw_rad, "estimate_sigma_yaw_rad", errors);
  require_positive(edge_sigma_m, "edge_sigma_m", errors);
  require_positive(edge_sigma_yaw_rad, "edge_sigma_yaw_rad", errors);
  if (!(min_score >= 0.0 && min_score <= 1.0)) {
    add_error("min_score must lie in [0, 1]", errors);
  }
  if (!errors.empty()) throw ConfigError("LaserLoopConfig: " + errors);
  matcher.validate();
}

double loop_gate_chi2(const Pose2& estimate, const PoseWithCovariance& match,
                      const LaserLoopConfig& config) {
  Vec3 innovation = match.pose.vector() - estimate.vector();
  innovation.z() = wrap_angle(innovation.z());
  const Vec3 sigma(config.estimate_sigma_m, config.estimate_sigma_m,
                   config.estimate_sigma_yaw_rad);
  const Cov3 S = match.cov + Cov3(sigma.cwiseAbs2().asDiagonal());
  return innovation.dot(S.ldlt().solve(innovation));
}

bool passes_loop_gate(const Pose2& estimate, const PoseWithCovariance& match,
                      const LaserLoopConfig& config) {
  return loop_gate_chi2(estimate, match, config) <= config.gate_chi2;
}

LaserLoopResult find_laser_loops(const LaserLog& laser, const TagPassages& passages,
                                 const std::vector<StampedPose>& corrected,
                                 const LaserLoopConfig& config) {
  config.validate();
  if (laser.poses.size() != laser.scans.size()) {
    throw std::invalid_argument("find_laser_loops: " + std::to_string(laser.poses.size()) +
                                " poses for " + std::to_string(laser.scans.size()) + " scans");
  }
  LaserLoopResult out;
  if (passages.empty() || laser.poses.empty() || corrected.empty()) return out;
  const std::vector<double> travel = travelled(laser.poses);
  const std::vector<std::size_t> nodes =
      keyframe_candidates(laser.poses, travel, passages.front().t_s, config.node_spacing_m);
  std::vector<Pose2> at;  // corrected pose of each node
  for (const std::size_t k : nodes) {
    at.push_back(interpolate(corrected, laser.poses[k].t_s).value_or(laser.poses[k].estimate.pose));
  }
  std::vector<std::size_t> keyframe_of(nodes.size(), nodes.size());  // node -> keyframe index
  const auto keyframe = [&](std::size_t n) {
    if (keyframe_of[n] == nodes.size()) {
      keyframe_of[n] = out.keyframes.size();
      const tracking::TrackedPose& p = laser.poses[nodes[n]];
      out.keyframes.push_back({p.t_s, p.estimate.pose, p.cov_since_tag});
    }
    return keyframe_of[n];
  };
  for (std::size_t j = 0; j < nodes.size(); ++j) {
    // The nearest earlier node at least min_travel_m back.
    double best = config.revisit_radius_m;
    std::size_t from = j;
    for (std::size_t i = 0; i < j && travel[nodes[j]] - travel[nodes[i]] >= config.min_travel_m;
         ++i) {
      const double d = (at[i].translation() - at[j].translation()).norm();
      if (d < best) {
        best = d;
        from = i;
      }
    }
    if (from == j) continue;
    ++out.candidates;
    const Pose2 estimate = at[from].between(at[j]);
    const auto m = match_revisit(laser, travel, nodes[from], nodes[j], estimate, config);
    if (!m || m->score < config.min_score) {
      ++out.low_score;
      continue;
    }
    const double chi2 = loop_gate_chi2(estimate, m->pose, config);
    if (!(chi2 <= config.gate_chi2)) {
      ++out.gated;
      continue;
    }
    const std::size_t a = keyframe(from);
    const std::size_t b = keyframe(j);
    out.loops.push_back({a, b, {m->pose.pose, edge_covariance(m->pose.cov, config)}, m->score, chi2});
  }
  sort_by_time(out);
  return out;
}

}  // namespace rfidslam::tags
