#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <map>
#include <numeric>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

#include "build_once.hpp"
#include "rfidslam/eval/alignment.hpp"
#include "rfidslam/eval/ate.hpp"
#include "rfidslam/experiments/datasets.hpp"
#include "rfidslam/experiments/kleiner.hpp"
#include "rfidslam/experiments/table.hpp"
#include "rfidslam/experiments/tag_slam_pipeline.hpp"
#include "rfidslam/experiments/tracking_experiments.hpp"
#include "rfidslam/graph/linear_solve.hpp"
#include "rfidslam/io/map_io.hpp"
#include "rfidslam/viz/plot.hpp"
#include "rfidslam/world/from_map.hpp"
#include "rfidslam/world/placement.hpp"

namespace rfidslam::experiments {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::vector<std::string> kNoiseNames{"clean", "low", "medium", "high", "bad"};

// The three dataset maps of about the paper's sizes, with their paper size.
const std::vector<std::pair<std::string, std::string>> kDatasetMaps{
    {"houseexpo_15ded3a1", "263"}, {"houseexpo_1eb932a2", "589"}, {"navtut_willow-full", "1240"}};

// A world from a dataset map, with slip zones and obstacles placed and no UHF tags.
world::World world_from_dataset(const std::string& name) {
  world::World w = world::world_from_occupancy(io::read_map(dataset_map_yaml(name)).grid, {});
  w.name = name;
  world::PlacementConfig placement;
  Rng rng = make_rng(1, "kleiner-" + name);
  world::place_obstacles(w, placement.obstacles, rng);
  world::place_slip_zones(w, placement.slip, rng);
  w.victims = world::place_victims(w, placement.victims, rng);
  return w;
}

// Worlds are built once per map and shared by the runs (read-only).
const world::World& cached_world(const std::string& map) {
  return build_once(map, [&] {
    const bool generated = map.find_first_not_of("0123456789.") == std::string::npos;
    return generated ? kleiner_world({.area_m2 = std::stod(map), .world_seed = 1})
                     : world_from_dataset(map);
  });
}

sim::OdometryNoiseLevel noise_level(const std::string& name) {
  const auto level = sim::parse_odometry_noise_level(name);
  if (!level) throw std::invalid_argument("unknown noise level " + name);
  return *level;
}

double path_length(const Trajectory& t) {
  double length = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    length += (t[i].pose.translation() - t[i - 1].pose.translation()).norm();
  }
  return length;
}

double mean_error(const std::optional<TrajectoryErrors>& e) {
  return e ? e->position_m.mean : std::nan("");
}

double mean_error(const std::optional<TagErrors>& e) {
  return e ? e->position_m.mean : std::nan("");
}

// Do the linear graph's edge covariances reflect the edges' actual error? For every edge
// between two tags, the normalised error e^T C^-1 e of its displacement against the true
// displacement of the tags (rotated into the tracked frame by the tracked trajectory's
// alignment to ground truth): chi^2 with 2 degrees of freedom if C is right, so mean 2 and
// 5 % of the edges above 5.99. Returns {mean, share above 5.99}; NaN without edges.
// The error of every edge of the group's linear tag graph against the true displacement of its
// two tags, rotated into the tracked frame by the tracked trajectory's alignment to ground
// truth (nullopt for an edge whose tags have no truth). Empty without a graph or truth.
std::vector<std::optional<Vec2>> edge_errors(const TagSlamPipelineResult& r, const Run& run) {
  const RobotOutcome& robot = r.robots.front();
  if (r.team.group_graphs.empty() || robot.truth.empty() || robot.tracked.empty()) return {};
  const Mat2 R_estimate_truth = eval::absolute_trajectory_error(robot.tracked, robot.truth)
                                    .T_truth_estimate.rotation()
                                    .transpose();
  std::unordered_map<TagId, Vec2> truth;
  for (const TagTruth& t : run.tag_truth) truth[t.tag] = t.position;
  const tags::TagGraph& g = r.team.group_graphs.front();
  std::vector<std::optional<Vec2>> out;
  for (const graph::PointEdge& e : g.graph.point_edges()) {
    const auto a = truth.find(g.tag_order.at(static_cast<std::size_t>(e.from.value)));
    const auto b = truth.find(g.tag_order.at(static_cast<std::size_t>(e.to.value)));
    if (a == truth.end() || b == truth.end()) {
      out.emplace_back();
    } else {
      out.emplace_back(e.measurement - R_estimate_truth * (b->second - a->second));
    }
  }
  return out;
}

std::pair<double, double> edge_consistency(const TagSlamPipelineResult& r, const Run& run) {
  const std::vector<std::optional<Vec2>> errors = edge_errors(r, run);
  if (errors.empty()) return {std::nan(""), std::nan("")};
  const std::vector<graph::PointEdge>& edges = r.team.group_graphs.front().graph.point_edges();
  double sum = 0.0;
  std::size_t over = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (!errors[i]) continue;
    const Vec2& error = *errors[i];
    const double nees = error.dot(edges[i].information * error);
    sum += nees;
    over += nees > 5.991 ? 1 : 0;
    ++n;
  }
  if (n == 0) return {std::nan(""), std::nan("")};
  return {sum / double(n), double(over) / double(n)};
}

// The best any re-weighting of the same edges could do: the linear tag graph solved again with
// each edge's covariance C replaced by C + e e^T, e = its actual error against truth (an edge
// carrying slip the detector missed is weighted down by exactly what it carries), then the
// trajectory corrected as usual. If this stays above the goal, no robust kernel, covariance
// inflation or switchable edge can reach it: the information (loops) is missing. NaN when the
// graph has no edges or an edge has no truth.
double edge_weight_oracle_m(const TagSlamPipelineResult& r, const Run& run,
                            const tags::TagSlamConfig& slam) {
  const std::vector<std::optional<Vec2>> errors = edge_errors(r, run);
  if (errors.empty()) return std::nan("");
  const tags::TagGraph& g = r.team.group_graphs.front();
  tags::TagGraph oracle = g;
  oracle.graph = graph::PoseGraph();
  for (const graph::PointVertex& v : g.graph.points()) oracle.graph.add_point(v);
  const std::vector<graph::PointEdge>& edges = g.graph.point_edges();
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (!errors[i]) return std::nan("");
    graph::PointEdge e = edges[i];
    const Cov2 C =
        e.information.ldlt().solve(Mat2::Identity()) + *errors[i] * errors[i]->transpose();
    e.information = C.ldlt().solve(Mat2::Identity());
    oracle.graph.add_edge(e);
  }
  if (g.tag_order.empty()) return std::nan("");
  oracle.graph.set_fixed(g.tag_vertex.at(g.tag_order.front()));
  if (!graph::solve_linear_positions(oracle.graph).solved) return std::nan("");
  const RobotOutcome& robot = r.robots.front();
  tags::TagSlamConfig linear = slam;
  linear.variant = tags::Variant::kLinear;
  const std::vector<tags::PoseCorrection> corrections =
      tags::passage_corrections(oracle, robot.track.tag_passages, linear);
  return eval::absolute_trajectory_error(tags::correct_trajectory(robot.tracked, corrections),
                                         robot.truth)
      .position_m.mean;
}

// Mean error of the tag map after the best similarity (Umeyama with scale) onto the true
// tags, and that scale: a uniform scale error of the odometry (wheel radii) is consistent with
// every loop, so no tag graph can see it; if it dominated, this error would be far below the
// rigid one. {NaN, NaN} with fewer than 3 tags.
std::pair<double, double> similarity_error_m(const std::vector<tags::TagEstimate>& estimates,
                                             const std::unordered_map<TagId, Vec2>& truth) {
  std::vector<Vec2> e;
  std::vector<Vec2> t;
  for (const tags::TagEstimate& tag : estimates) {
    const auto it = truth.find(tag.tag);
    if (it == truth.end()) continue;
    e.push_back(tag.position);
    t.push_back(it->second);
  }
  if (e.size() < 3) return {std::nan(""), std::nan("")};
  // The rotation of the similarity is the rigid one (Umeyama 1991); the scale is then the
  // least-squares factor between the centred point sets.
  const Mat2 R = eval::align_rigid(e, t).rotation();
  const Vec2 mean_e = std::accumulate(e.begin(), e.end(), Vec2(Vec2::Zero())) / double(e.size());
  const Vec2 mean_t = std::accumulate(t.begin(), t.end(), Vec2(Vec2::Zero())) / double(t.size());
  double along = 0.0;
  double spread = 0.0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    along += (t[i] - mean_t).dot(R * (e[i] - mean_e));
    spread += (e[i] - mean_e).squaredNorm();
  }
  const double scale = along / spread;
  double sum = 0.0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    sum += (mean_t + scale * R * (e[i] - mean_e) - t[i]).norm();
  }
  return {sum / double(e.size()), scale};
}

// Where the corrected error comes from. The corrected trajectory is the tracked one moved by
// corrections at the passages and interpolated between them, so its error has two sources: the
// corrections (how well the graph placed the tags) and the segments between passages (how the
// tracked motion deviates from the interpolated correction). Two oracles separate them, both
// with the same interpolation: "oracle_tags" corrects each passage from the TRUE tag position
// (linear rule, tracked yaw), "oracle_poses" sets each passage to the TRUE robot pose; both
// brought into the tracked frame by the tracked trajectory's alignment. Also the share of
// samples outside [first, last passage] (rigidly moved only) and their mean error.
std::map<std::string, double> error_decomposition(const TagSlamPipelineResult& r,
                                                  const Run& run,
                                                  const tags::TagSlamConfig& slam) {
  std::map<std::string, double> out;
  const RobotOutcome& robot = r.robots.front();
  const tags::TagPassages& passages = robot.track.tag_passages;
  if (passages.empty() || robot.truth.empty() || robot.tracked.empty()) return out;
  const Pose2 T_estimate_truth =
      eval::absolute_trajectory_error(robot.tracked, robot.truth).T_truth_estimate.inverse();
  std::unordered_map<TagId, Vec2> truth;
  for (const TagTruth& t : run.tag_truth) truth[t.tag] = t.position;
  std::vector<tags::PoseCorrection> by_tag;
  std::vector<tags::PoseCorrection> by_pose;
  for (const tags::TagPassage& p : passages) {
    const Pose2& X = p.pose.pose;
    const auto tag = truth.find(p.tag);
    if (tag != truth.end()) {
      const Vec2 l = T_estimate_truth.act(tag->second);
      by_tag.push_back({p.t_s, X, Pose2(l - X.rotation() * slam.graph.antenna_offset_m, X.yaw())});
    }
    if (const auto pose = interpolate(robot.truth, p.t_s)) {
      by_pose.push_back({p.t_s, X, T_estimate_truth * *pose});
    }
  }
  const auto error = [&](const std::vector<tags::PoseCorrection>& c) {
    return eval::absolute_trajectory_error(tags::correct_trajectory(robot.tracked, c), robot.truth)
        .position_m.mean;
  };
  out["oracle_tags_mean_m"] = error(by_tag);
  const auto [similarity_error, scale] = similarity_error_m(r.team.group_tags.front(), truth);
  out["tag_error_similarity_m"] = similarity_error;
  out["tag_scale"] = scale;
  out["oracle_poses_mean_m"] = error(by_pose);
  const double t0 = passages.front().t_s;
  const double t1 = passages.back().t_s;
  const eval::AteResult ate = eval::absolute_trajectory_error(robot.corrected, robot.truth);
  const eval::Association a = eval::associate(robot.corrected, robot.truth);
  double outside_sum = 0.0;
  std::size_t outside = 0;
  for (std::size_t i = 0; i < a.pairs.size() && i < ate.position_errors_m.size(); ++i) {
    if (a.pairs[i].t_s >= t0 && a.pairs[i].t_s <= t1) continue;
    outside_sum += ate.position_errors_m[i];
    ++outside;
  }
  out["outside_passages_share"] =
      a.pairs.empty() ? std::nan("") : double(outside) / double(a.pairs.size());
  out["outside_passages_mean_m"] = outside ? outside_sum / double(outside) : std::nan("");
  return out;
}

// Squared Mahalanobis distance of an estimate of a relative pose from the true one (3 dof:
// 3 when the covariance is right). Not eval::nees, which throws on a covariance that is not
// positive definite: the tracker restarts the odometry since a keyframe from a zero covariance
// and grows it by (distance, turn) steps, which add translation variance along the heading
// only, so right after a keyframe it can be singular; one such scan must not end a sweep's run.
double relative_nees(const PoseWithCovariance& estimate, const Pose2& truth) {
  Vec3 e = estimate.pose.vector() - truth.vector();
  e.z() = wrap_angle(e.z());
  return e.dot(estimate.cov.ldlt().solve(e));
}

// The true motion from a scan's keyframe to the scan; nullopt where the truth does not cover
// both instants.
std::optional<Pose2> true_motion(const Trajectory& truth, const tracking::ScanLogEntry& s) {
  const auto from = interpolate(truth, s.keyframe_t_s);
  const auto to = interpolate(truth, s.t_s);
  if (!from || !to) return std::nullopt;
  return from->between(*to);
}

double translation_error_m(const PoseWithCovariance& estimate, const Pose2& truth) {
  return (estimate.pose.translation() - truth.translation()).norm();
}

// The truth states where the robot slips or is stuck and the tracker flagged no slip (no slip
// interval holds the state's time), as a running count over the states for range queries.
class MissedSlip {
 public:
  MissedSlip(const std::vector<TruthState>& truth, const std::vector<tracking::SlipInterval>& slips)
      : truth_(truth), count_(truth.size() + 1, 0) {
    std::size_t k = 0;  // the first interval that does not end before the state
    for (std::size_t i = 0; i < truth.size(); ++i) {
      const double t = truth[i].t_s;
      while (k < slips.size() && slips[k].t_end_s < t) ++k;
      const bool flagged = k < slips.size() && slips[k].t_begin_s < t;
      const bool missed = (truth[i].slipping || truth[i].stuck) && !flagged;
      count_[i + 1] = count_[i] + (missed ? 1 : 0);
    }
  }

  /// Whether a missed state lies in (t0_s, t1_s].
  bool between(double t0_s, double t1_s) const {
    return count_[first_after(t1_s)] > count_[first_after(t0_s)];
  }

 private:
  std::size_t first_after(double t_s) const {
    return static_cast<std::size_t>(
        std::upper_bound(truth_.begin(), truth_.end(), t_s,
                         [](double t, const TruthState& state) { return t < state.t_s; }) -
        truth_.begin());
  }

  const std::vector<TruthState>& truth_;
  std::vector<std::size_t> count_;  // count_[i]: missed states among the first i
};

// Sums over the scans of a run that laser_diagnostics' columns are the means of.
struct LaserSums {
  std::size_t matched = 0;
  // Every scored scan (matched or gated): NEES of the match, the odometry and their fusion.
  double match_nees = 0.0, odometry_nees = 0.0, fused_nees = 0.0;
  std::size_t scored = 0;
  // Gated matches: how many were nearer the true translation than the odometry; of them, the
  // ones whose stretch since the keyframe holds slip the tracker did not flag, and how many of
  // those were nearer.
  double gated_better = 0.0;
  std::size_t gated = 0;
  double gated_slip_better = 0.0;
  std::size_t gated_slip = 0;
  // Accepted matches: NEES, squared error along / across the keyframe's heading.
  double accepted_nees = 0.0, along2 = 0.0, across2 = 0.0;
  std::size_t accepted = 0;
  // Accepted matches that made a keyframe: translation error of the fused step and odometry's.
  double step_fused = 0.0, step_odometry = 0.0;
  std::size_t steps = 0;
};

void add_accepted(const tracking::ScanLogEntry& s, const Pose2& truth, double match_nees,
                  const PoseWithCovariance& fused_step, LaserSums& sums) {
  const Vec2 error = s.match_relative.pose.translation() - truth.translation();
  sums.accepted_nees += match_nees;
  sums.along2 += error.x() * error.x();
  sums.across2 += error.y() * error.y();
  ++sums.accepted;
  if (!s.keyframe) return;
  sums.step_fused += translation_error_m(fused_step, truth);
  sums.step_odometry += translation_error_m(s.odometry_relative, truth);
  ++sums.steps;
}

void add_gated(const tracking::ScanLogEntry& s, const Pose2& truth, bool missed_slip,
               LaserSums& sums) {
  const double better = translation_error_m(s.match_relative, truth) <
                                translation_error_m(s.odometry_relative, truth)
                            ? 1.0
                            : 0.0;
  ++sums.gated;
  sums.gated_better += better;
  if (!missed_slip) return;
  ++sums.gated_slip;
  sums.gated_slip_better += better;
}

// One matched or gated scan against the true motion since its keyframe; missed_slip: the
// truth slips or is stuck somewhere in that stretch where the tracker flagged no slip.
void add_scored(const tracking::ScanLogEntry& s, const Pose2& truth, bool missed_slip,
                LaserSums& sums) {
  const PoseWithCovariance fused_step = fuse(s.odometry_relative, s.match_relative);
  const double match_nees = relative_nees(s.match_relative, truth);
  sums.match_nees += match_nees;
  sums.odometry_nees += relative_nees(s.odometry_relative, truth);
  sums.fused_nees += relative_nees(fused_step, truth);
  ++sums.scored;
  if (s.gated) {
    add_gated(s, truth, missed_slip, sums);
  } else {
    add_accepted(s, truth, match_nees, fused_step, sums);
  }
}

std::map<std::string, double> laser_columns(const LaserSums& sums, std::size_t scan_count) {
  const double scans = static_cast<double>(scan_count);
  const auto mean = [](double sum, std::size_t n) { return n ? sum / double(n) : std::nan(""); };
  return {{"laser_matched_share", scans > 0 ? double(sums.matched) / scans : std::nan("")},
          {"laser_gated_share", scans > 0 ? double(sums.gated) / scans : std::nan("")},
          {"laser_match_nees", mean(sums.match_nees, sums.scored)},
          {"laser_odometry_nees", mean(sums.odometry_nees, sums.scored)},
          {"laser_fused_nees", mean(sums.fused_nees, sums.scored)},
          {"laser_gated_match_better_share", mean(sums.gated_better, sums.gated)},
          {"laser_gated_missed_slip_share", mean(double(sums.gated_slip), sums.gated)},
          {"laser_gated_missed_slip_match_better_share",
           mean(sums.gated_slip_better, sums.gated_slip)},
          {"laser_gated_other_match_better_share",
           mean(sums.gated_better - sums.gated_slip_better, sums.gated - sums.gated_slip)},
          {"laser_accepted_match_nees", mean(sums.accepted_nees, sums.accepted)},
          {"laser_match_along_rms_m", std::sqrt(mean(sums.along2, sums.accepted))},
          {"laser_match_across_rms_m", std::sqrt(mean(sums.across2, sums.accepted))},
          {"laser_keyframe_fused_error_m", mean(sums.step_fused, sums.steps)},
          {"laser_keyframe_odometry_error_m", mean(sums.step_odometry, sums.steps)}};
}

// How the scan matcher did on this run, against the truth: every scan match the tracker made
// (fused or rejected by its odometry gate) is relative to its keyframe, as is the pure odometry
// since that keyframe it was checked against; both are scored against the true motion between
// the two instants. Shares of scans matched and gated; the mean NEES (3 dof) of the matches,
// of the odometry and of their fusion (what a keyframe step carries into the edges); and for
// the gated matches the share where the match was nearer the true translation than the
// odometry (a gate that rejects good matches throws away the laser's evidence of slip).
// Of the accepted matches alone: their NEES, and their error along and across the keyframe's
// heading (rms; along is the corridor's direction in a corridor). At the matched scans that
// made a keyframe: the mean translation error of the fused step (what the keyframe carries on)
// and of the pure odometry's; the laser helps a step only where the first is the smaller.
// And of the gated matches, the share whose stretch holds slip the tracker missed (the truth
// slips or is stuck, no slip interval covers it), and the share nearer the truth among those
// and among the others: a rule that took a gated match as slip would need to tell the two apart
// (docs/tags.md, session 10).
std::map<std::string, double> laser_diagnostics(const RobotOutcome& robot, const Run& run) {
  const MissedSlip missed(run.truth, robot.track.slips);
  LaserSums sums;
  for (const tracking::ScanLogEntry& s : robot.track.scans) {
    if (s.status == tracking::ScanStatus::kMatched) ++sums.matched;
    if (s.status != tracking::ScanStatus::kMatched && !s.gated) continue;
    if (const std::optional<Pose2> truth = true_motion(robot.truth, s)) {
      add_scored(s, *truth, missed.between(s.keyframe_t_s, s.t_s), sums);
    }
  }
  return laser_columns(sums, robot.track.scans.size());
}

// The seed of a run's simulation: that of the same repetition of the cell with the odometry
// tracker, so that a laser cell tracks exactly the simulations of its odometry twin and the
// two trackers compare paired (the tracker does not enter the simulation).
std::uint64_t simulation_seed(const RunSpec& spec) {
  Params simulated = spec.params;
  const auto tracker = simulated.find("tracker");
  if (tracker == simulated.end() || tracker->second == "odometry") return spec.seed;
  tracker->second = "odometry";
  return run_seed(spec.master_seed, simulated, spec.repetition);
}

// Beyond the paper (docs/tags.md, session 11): the linear correction again with the laser's own
// loops (tags::LaserLoopConfig), where the robot revisits a place without passing a tag. The
// run's other columns stay the tag graph's alone, so the decomposition compares the same oracles.
std::map<std::string, double> laser_loop_columns(const std::vector<Run>& runs,
                                                 TagSlamPipelineConfig config,
                                                 TagSlamPipelineResult& r) {
  config.slam.variant = tags::Variant::kLinear;
  config.slam.optimizer.robust = {};
  config.slam.laser_loops.enabled = true;
  correct_runs(runs, config, r);
  const RobotOutcome& robot = r.robots.front();
  const tags::LaserLoopSummary& loops = r.team.group_laser_loops.front();
  return {{"corrected_laser_loops_mean_m", mean_error(robot.corrected_errors)},
          {"corrected_laser_loops_final_m",
           robot.corrected_errors ? robot.corrected_errors->final_position_m : std::nan("")},
          {"tag_error_laser_loops_m", mean_error(r.tag_errors_after)},
          {"laser_loops_candidates", static_cast<double>(loops.candidates)},
          {"laser_loops_accepted", static_cast<double>(loops.accepted)},
          {"laser_loops_dropped", static_cast<double>(loops.dropped)},
          {"correction_laser_loops_s", r.slam_seconds}};
}

// One simulated run, tracked as the cell's "tracker" says (odometry: the four encoders, the
// IMU and the slip detector, the paper's Fig. 3 setting of correcting odometry-based
// trajectories; laser: the same plus scan matching, as the paper's robot had a laser), then
// corrected with the linear and with the non-linear variant (laser: and with the laser loops).
std::map<std::string, double> fig3ab_run(const RunSpec& spec) {
  const std::string& map = spec.params.at("map");
  KleinerScenario scenario{.noise = noise_level(spec.params.at("noise")),
                           .run_seed = simulation_seed(spec)};
  const auto drops = spec.params.find("drops");
  if (drops != spec.params.end() && drops->second == "dense") scenario.dropper = dense_dropper();
  // tour=return: after the search tour the robot drives back along it to the entry (not the
  // paper's protocol; measured as a variant, docs/tags.md session 5).
  const auto tour = spec.params.find("tour");
  scenario.return_to_start = tour != spec.params.end() && tour->second == "return";
  const Run run = simulate_kleiner_run(cached_world(map), scenario);
  const std::vector<Run> runs{run};
  TagSlamPipelineConfig config;
  const auto tracker = spec.params.find("tracker");
  config.tracker.use_scan_matching = tracker != spec.params.end() && tracker->second == "laser";
  if (config.tracker.use_scan_matching) {
    // The robot's own motion noise per keyframe step, as tracking-drift uses: the default (2.5 cm
    // per step) trusts the matches over encoders that are ~3 mm off (docs/tags.md, session 8).
    config.tracker = with_robot_motion_noise(config.tracker, kleiner_robot(scenario));
  }
  config.build_map = false;
  // The robot's own slip detector, trained on other drives at its noise level (Kleiner Sec. IV).
  const tracking::SlipModel& slip = kleiner_slip_models(scenario.noise).tree;
  TagSlamPipelineResult r = track_runs(runs, config, &slip);
  correct_runs(runs, config, r);
  const RobotOutcome& robot = r.robots.front();
  const auto [nees, nees_over] = edge_consistency(r, run);
  std::map<std::string, double> decomposition = error_decomposition(r, run, config.slam);
  std::map<std::string, double> out{
      {"odometry_mean_m", mean_error(robot.odometry_errors)},
      {"odometry_final_m",
       robot.odometry_errors ? robot.odometry_errors->final_position_m : std::nan("")},
      {"tracked_mean_m", mean_error(robot.tracked_errors)},
      {"corrected_mean_m", mean_error(robot.corrected_errors)},
      {"corrected_final_m",
       robot.corrected_errors ? robot.corrected_errors->final_position_m : std::nan("")},
      {"tag_error_before_m", mean_error(r.tag_errors_before)},
      {"tag_error_after_m", mean_error(r.tag_errors_after)},
      {"edge_nees_mean", nees},
      {"edge_nees_over_share", nees_over},
      {"tags", static_cast<double>(run.hf_drops.size())},
      {"passages", static_cast<double>(robot.track.tag_passages.size())},
      {"loop_closures", static_cast<double>(r.team.group_graphs.front().loop_closures)},
      {"tour_m", path_length(robot.truth)},
      {"tracking_s", r.tracking_seconds},
      {"correction_s", r.slam_seconds}};
  out.merge(decomposition);
  if (config.tracker.use_scan_matching) out.merge(laser_diagnostics(robot, run));
  out["oracle_edge_weights_mean_m"] = edge_weight_oracle_m(r, run, config.slam);
  // How well the slip detector did on this run (samples labelled slipping or stuck).
  const tracking::ClassificationStats detection =
      tracking::evaluate_slip(slip, tracking::slip_dataset(run, slip.window_s));
  out["slip_recall"] = detection.recall();
  out["slip_precision"] = detection.precision();
  // The same linear graph with a Huber kernel at the chi^2 95 % bound (2 dof): the edge NEES
  // is heavy-tailed at high noise.
  config.slam.optimizer.robust = {.type = graph::RobustKernelType::kHuber,
                                  .delta = std::sqrt(5.991)};
  correct_runs(runs, config, r);
  out["corrected_huber_mean_m"] = mean_error(r.robots.front().corrected_errors);
  out["tag_error_huber_m"] = mean_error(r.tag_errors_after);
  // ... and with a redescending Cauchy kernel at the same scale.
  config.slam.optimizer.robust = {.type = graph::RobustKernelType::kCauchy,
                                  .delta = std::sqrt(5.991)};
  correct_runs(runs, config, r);
  out["corrected_cauchy_mean_m"] = mean_error(r.robots.front().corrected_errors);
  config.slam.optimizer.robust = {};
  config.slam.variant = tags::Variant::kNonlinear;
  correct_runs(runs, config, r);
  out["corrected_nonlinear_mean_m"] = mean_error(r.robots.front().corrected_errors);
  out["tag_error_nonlinear_m"] = mean_error(r.tag_errors_after);
  out["correction_nonlinear_s"] = r.slam_seconds;
  if (config.tracker.use_scan_matching) out.merge(laser_loop_columns(runs, config, r));
  return out;
}

// One plot per map: mean error and std against the noise level for the three trajectories.
void fig3ab_report(const std::vector<RunResult>& results, const fs::path& out) {
  const std::vector<SummaryRow> rows = summarize_by_cell(results);
  write_summary_csv(out / "summary.csv", rows);
  write_runs_csv(out / "runs.csv", results);
  // Per map: odometry, then tracked / linear / non-linear for each tracker present.
  std::map<std::string, std::map<std::string, std::vector<const SummaryRow*>>> by_map;
  for (const SummaryRow& row : rows) {
    const auto tracker = row.params.find("tracker");
    by_map[row.params.at("map")][tracker == row.params.end() ? "odometry" : tracker->second]
        .push_back(&row);
  }
  for (const auto& [map, trackers] : by_map) {
    viz::LinePlot plot{"Position error, map " + map,
                       "odometry noise level (0 = clean)",
                       "mean position error [m]",
                       {},
                       {},
                       {}};
    std::vector<std::tuple<std::string, std::string, std::vector<const SummaryRow*>>> lines;
    const auto& odometry_cells =
        trackers.contains("odometry") ? trackers.at("odometry") : trackers.begin()->second;
    lines.emplace_back("odometry_mean_m", "odometry", odometry_cells);
    for (const auto& [tracker, cells] : trackers) {
      const std::string name = tracker == "laser" ? "EKF + scan matching" : "EKF";
      lines.emplace_back("tracked_mean_m", name + " (odometry, IMU, slip detector)", cells);
      lines.emplace_back("corrected_mean_m", name + ", RFID corrected, linear", cells);
      lines.emplace_back("corrected_nonlinear_mean_m", name + ", RFID corrected, non-linear",
                         cells);
    }
    for (const auto& [key, label, cells] : lines) {
      viz::Series s{label, {}, {}, {}, {}, true, true};
      for (const SummaryRow* row : cells) {
        const auto level =
            std::find(kNoiseNames.begin(), kNoiseNames.end(), row->params.at("noise"));
        s.x.push_back(static_cast<double>(level - kNoiseNames.begin()));
        s.y.push_back(row->stats.at(key).mean);
        s.y_error.push_back(row->stats.at(key).std);
      }
      plot.series.push_back(std::move(s));
    }
    viz::render_plot(plot, out / ("fig3ab_" + map + ".png"));
  }
}

// Mean position error of one group's corrected trajectories under ONE rigid alignment: a
// merged map is only as good as its robots agree.
double group_error_m(const TagSlamPipelineResult& r, const std::vector<std::size_t>& group) {
  std::vector<eval::PosePair> pairs;
  for (const std::size_t k : group) {
    const RobotOutcome& robot = r.robots[k];
    if (robot.truth.empty()) return std::nan("");
    const eval::Association a = eval::associate(robot.corrected, robot.truth);
    pairs.insert(pairs.end(), a.pairs.begin(), a.pairs.end());
  }
  if (pairs.size() < 2) return std::nan("");
  return eval::absolute_trajectory_error(pairs).position_m.mean;
}

// The team's error when every robot joined one map; NaN when the runs split into groups.
double team_error_m(const TagSlamPipelineResult& r) {
  if (r.team.groups.size() != 1) return std::nan("");
  return group_error_m(r, r.team.groups.front());
}

// The mean over the groups of a split team of each group's own error: each part of a split
// map is only as good as its robots agree.
double groups_error_m(const TagSlamPipelineResult& r) {
  double sum = 0.0;
  for (const std::vector<std::size_t>& group : r.team.groups) sum += group_error_m(r, group);
  return sum / static_cast<double>(r.team.groups.size());
}

// Tags in the team's maps, all groups together (a tag belongs to one group: groups are the
// robots tied by shared tags).
std::size_t mapped_tags(const TagSlamPipelineResult& r) {
  std::size_t n = 0;
  for (const std::vector<tags::TagEstimate>& group : r.team.group_tags) n += group.size();
  return n;
}

std::map<std::string, double> team_run(const RunSpec& spec) {
  const std::string& map = spec.params.at("map");
  const std::size_t robots = std::stoul(spec.params.at("robots"));
  KleinerScenario scenario{.noise = sim::OdometryNoiseLevel::kMedium, .run_seed = spec.seed};
  // tour=cover: the search tour shared out, which covers most of the building; a number: each
  // robot drives that many metres from its random start, so robots share few tags or none.
  const std::string& tour = spec.params.at("tour");
  if (tour != "cover") scenario.max_tour_m = std::stod(tour) * double(robots);
  const std::vector<Run> runs = simulate_kleiner_team(cached_world(map), scenario, robots);
  TagSlamPipelineConfig config;
  config.tracker.use_scan_matching = false;
  config.build_map = false;
  const TagSlamPipelineResult r =
      run_tag_slam_pipeline(runs, config, &kleiner_slip_models(scenario.noise).tree);
  // Tags passed by more than one robot: what ties the robots' maps together.
  std::unordered_map<TagId, std::size_t> readers;
  for (const RobotOutcome& robot : r.robots) {
    std::unordered_map<TagId, bool> own;
    for (const tracking::TagPassage& p : robot.track.tag_passages) own[p.tag] = true;
    for (const auto& entry : own) ++readers[entry.first];
  }
  const auto shared = std::count_if(readers.begin(), readers.end(),
                                    [](const auto& entry) { return entry.second > 1; });
  double each_robot = 0.0;
  for (const RobotOutcome& robot : r.robots) {
    each_robot += robot.corrected_errors ? robot.corrected_errors->position_m.mean : std::nan("");
  }
  return {{"groups", static_cast<double>(r.team.groups.size())},
          {"merged", r.team.groups.size() == 1 ? 1.0 : 0.0},
          {"team_error_m", team_error_m(r)},
          {"groups_error_m", groups_error_m(r)},
          {"robot_error_m", each_robot / static_cast<double>(robots)},
          {"tag_error_m", r.tag_errors_after ? r.tag_errors_after->position_m.mean : std::nan("")},
          {"tags", static_cast<double>(mapped_tags(r))},
          {"shared_tags", static_cast<double>(shared)}};
}

void team_report(const std::vector<RunResult>& results, const fs::path& out) {
  write_summary_csv(out / "summary.csv", summarize_by_cell(results));
  write_runs_csv(out / "runs.csv", results);
}

// Synthetic building for the timing sweep: n tags on a square lattice 2 m apart, passed by a
// lawn-mower sweep along the rows and then along the columns (every tag twice: loops
// everywhere), with a displacement covariance of 0.05 m^2 per metre.
tags::TagPassages lattice_passages(std::size_t n, std::uint64_t seed) {
  const auto side = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
  Rng rng(seed);
  std::normal_distribution<double> noise(0.0, 0.05);
  tags::TagPassages out;
  Vec2 tracked = Vec2::Zero();
  Vec2 previous_truth = Vec2::Zero();
  const auto visit = [&](std::size_t row, std::size_t col) {
    const std::size_t id = row * side + col;
    if (id >= n) return;
    const Vec2 truth(2.0 * static_cast<double>(col), 2.0 * static_cast<double>(row));
    const double d = (truth - previous_truth).norm();
    tracked += (truth - previous_truth) + Vec2(noise(rng), noise(rng)) * std::sqrt(d);
    previous_truth = truth;
    tags::TagPassage p;
    p.tag = TagId{id + 1};
    p.t_s = static_cast<double>(out.size());
    p.pose.pose = Pose2(tracked, 0.0);
    p.displacement_cov.topLeftCorner<2, 2>() = 0.05 * std::max(d, 0.1) * Mat2::Identity();
    out.push_back(p);
  };
  for (std::size_t r = 0; r < side; ++r) {
    for (std::size_t c = 0; c < side; ++c) visit(r, r % 2 == 0 ? c : side - 1 - c);
  }
  for (std::size_t c = 0; c < side; ++c) {
    for (std::size_t r = 0; r < side; ++r) visit(c % 2 == 0 ? side - 1 - r : r, c);
  }
  return out;
}

std::map<std::string, double> timing_run(const RunSpec& spec) {
  const auto n = static_cast<std::size_t>(std::stoul(spec.params.at("tags")));
  const tags::TagPassages passages = lattice_passages(n, spec.seed);
  std::vector<StampedPose> tracked;
  for (const tags::TagPassage& p : passages) tracked.push_back({p.t_s, p.pose.pose});
  tags::TagSlamConfig config;
  config.tag_covariances = false;
  const auto t0 = Clock::now();
  tags::TagGraph g = tags::build_linear_tag_graph(passages, config.graph);
  const auto t1 = Clock::now();
  const tags::SolveSummary s = tags::solve_tag_graph(g, config);
  const auto t2 = Clock::now();
  const auto corrected =
      tags::correct_trajectory(tracked, tags::passage_corrections(g, passages, config));
  const auto t3 = Clock::now();
  const auto sec = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  if (!s.solved) throw std::runtime_error("timing: linear solve failed: " + s.message);
  return {{"build_s", sec(t0, t1)},
          {"solve_s", sec(t1, t2)},
          {"correct_s", sec(t2, t3)},
          {"total_s", sec(t0, t3)},
          {"edges", static_cast<double>(g.graph.edge_count())},
          {"passages", static_cast<double>(corrected.size())}};
}

void timing_report(const std::vector<RunResult>& results, const fs::path& out) {
  const std::vector<SummaryRow> rows = summarize_by_cell(results);
  write_summary_csv(out / "summary.csv", rows);
  write_runs_csv(out / "runs.csv", results);
  viz::Series total{"build + solve + correct", {}, {}, {}, {}, true, true};
  for (const SummaryRow& row : rows) {
    total.x.push_back(std::log10(std::stod(row.params.at("tags"))));
    total.y.push_back(std::log10(row.stats.at("total_s").median));
  }
  viz::render_plot(
      {"Linear Lu & Milios correction time", "log10 tags", "log10 seconds", {total}, {}, {}},
      out / "timing.png");
}

}  // namespace

// The paper's Fig. 3 setting: odometry-based tracking, the robot's own drops, one search tour.
const Selection kFig3abPaperProtocol = {
    {"tracker", {"odometry"}}, {"drops", {"preset"}}, {"tour", {"search"}}};

Experiment kleiner_fig3ab_experiment() {
  return {"kleiner-fig3ab",
          "Kleiner Fig. 3a/b: odometry vs RFID-corrected error (linear and non-linear), generated "
          "263/589/1240 m^2, 5 noise levels, tracker with odometry only or with the laser; "
          "preset or dense drops; search tour or back to the start",
          100,
          [] {
            return cartesian_cells({{"map", {"263", "589", "1240"}},
                                    {"noise", kNoiseNames},
                                    {"tracker", {"odometry", "laser"}},
                                    {"drops", {"preset", "dense"}},
                                    {"tour", {"search", "return"}}});
          },
          fig3ab_run,
          fig3ab_report,
          kFig3abPaperProtocol};
}

Experiment kleiner_fig3ab_maps_experiment() {
  return {"kleiner-fig3ab-maps",
          "Kleiner Fig. 3a/b on dataset maps of similar size (HouseExpo 262/553, Willow 1333 m^2)",
          100,
          [] {
            std::vector<std::string> maps;
            for (const auto& [name, size] : kDatasetMaps) maps.push_back(name);
            return cartesian_cells({{"map", maps},
                                    {"noise", kNoiseNames},
                                    {"tracker", {"odometry", "laser"}},
                                    {"drops", {"preset", "dense"}},
                                    {"tour", {"search", "return"}}});
          },
          fig3ab_run,
          fig3ab_report,
          kFig3abPaperProtocol};
}

Experiment kleiner_team_experiment() {
  return {"kleiner-team",
          "Kleiner Sec. IV: 1-3 robots starting at unknown places and times, merged through "
          "shared tags: team vs single-robot error; tours sharing out the search tour or of "
          "100 / 50 m each (few shared tags, maps that split)",
          20,
          [] {
            return cartesian_cells({{"map", {"589", "1240"}},
                                    {"robots", {"1", "2", "3"}},
                                    {"tour", {"cover", "100", "50"}}});
          },
          team_run,
          team_report};
}

Experiment kleiner_timing_experiment() {
  return {"kleiner-timing",
          "Kleiner Sec. VI: linear correction time from 50 to 10^5 tags",
          5,
          [] {
            return cartesian_cells({{"tags", {"50", "500", "5000", "50000", "100000"}}});
          },
          timing_run,
          timing_report};
}

}  // namespace rfidslam::experiments
