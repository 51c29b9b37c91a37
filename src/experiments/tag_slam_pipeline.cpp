#include "rfidslam/experiments/tag_slam_pipeline.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "rfidslam/eval/alignment.hpp"
#include "rfidslam/tracking/track_trajectories.hpp"

namespace rfidslam::experiments {
namespace {

using Clock = std::chrono::steady_clock;
using tracking::dead_reckoning_trajectory;
using tracking::tracked_trajectory;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::optional<TrajectoryErrors> errors_against(const Trajectory& estimate,
                                               const Trajectory& truth) {
  if (truth.empty() || estimate.empty()) return std::nullopt;
  const eval::AteResult ate = eval::absolute_trajectory_error(estimate, truth);
  if (ate.position_m.count == 0) return std::nullopt;
  return TrajectoryErrors{ate.position_m, ate.heading_deg, ate.position_errors_m.back()};
}

// Tags of group 0 where they were first read, in the group's frame.
std::vector<tags::TagEstimate> tags_at_first_passage(const tags::TeamSlamResult& team,
                                                     const std::vector<tags::RobotLog>& logs,
                                                     const tags::TagGraphConfig& config) {
  std::vector<tags::TagEstimate> out;
  std::unordered_map<TagId, std::size_t> index;
  if (team.groups.empty()) return out;
  for (const std::size_t r : team.groups.front()) {
    for (const tags::TagPassage& p : logs[r].passages) {
      const auto [it, inserted] = index.emplace(p.tag, out.size());
      if (inserted) {
        out.push_back({p.tag, p.pose.pose.act(config.antenna_offset_m) + team.initial_offset[r]});
      }
      ++out[it->second].passages;
    }
  }
  return out;
}

std::optional<TagErrors> tag_errors(const std::vector<tags::TagEstimate>& estimates,
                                    const std::vector<TagTruth>& truth) {
  std::unordered_map<TagId, Vec2> true_position;
  for (const TagTruth& t : truth) true_position[t.tag] = t.position;
  std::vector<Vec2> est;
  std::vector<Vec2> tru;
  for (const tags::TagEstimate& e : estimates) {
    const auto it = true_position.find(e.tag);
    if (it == true_position.end()) continue;
    est.push_back(e.position);
    tru.push_back(it->second);
  }
  if (est.empty()) return std::nullopt;
  return TagErrors{eval::point_set_error(est, tru, eval::AlignmentMode::kRigid).position_m,
                   est.size()};
}

mapping::BuiltMap group_map(const std::vector<Run>& runs,
                            const std::vector<RobotOutcome>& robots,
                            const std::vector<std::size_t>& members,
                            const mapping::MapBuildConfig& config) {
  Trajectory all;
  for (const std::size_t r : members) {
    all.insert(all.end(), robots[r].corrected.begin(), robots[r].corrected.end());
  }
  mapping::BuiltMap map{mapping::OccupancyGrid(mapping::limits_around(all, config), config.grid)};
  for (const std::size_t r : members) {
    mapping::insert_scans(runs[r].scans, robots[r].corrected,
                          runs[r].info.robot_description.T_robot_laser, config, map);
  }
  return map;
}

// Routes from robot 0's start to every victim. The simulator has no victim detector, so the
// victims' true positions are brought into the map frame by the inverse of robot 0's
// alignment to ground truth.
std::vector<VictimRoute> victim_routes(const Run& run,
                                       const RobotOutcome& robot,
                                       const std::vector<tags::TagEstimate>& tags,
                                       const std::vector<tags::TagLink>& links) {
  std::vector<VictimRoute> out;
  if (run.victim_truth.empty() || robot.truth.empty() || robot.corrected.empty()) return out;
  const eval::AteResult ate = eval::absolute_trajectory_error(robot.corrected, robot.truth);
  const Pose2 T_map_truth = ate.T_truth_estimate.inverse();
  const Vec2 entry = robot.corrected.front().pose.translation();
  for (const VictimTruth& v : run.victim_truth) {
    if (auto route = tags::route_along_tags(tags, links, entry, T_map_truth.act(v.position))) {
      out.push_back({v.id, std::move(*route)});
    }
  }
  return out;
}

// The antenna uncertainty from the robot's description when it has one: a tag anywhere under
// the rectangular antenna, uniform, has std. dev. side / sqrt(12) along each side.
tags::TagSlamConfig slam_config_for(const std::vector<Run>& runs, tags::TagSlamConfig config) {
  if (runs.empty()) return config;
  const RobotDescription& robot = runs.front().info.robot_description;
  if ((robot.hf_antenna_size_m.array() > 0.0).all()) {
    config.graph.antenna_along_sigma_m = robot.hf_antenna_size_m.x() / std::sqrt(12.0);
    config.graph.antenna_across_sigma_m = robot.hf_antenna_size_m.y() / std::sqrt(12.0);
    config.graph.antenna_offset_m = robot.T_robot_hf_antenna.translation();
  }
  return config;
}

}  // namespace

void TagSlamPipelineConfig::validate() const {
  tracker.validate();
  slam.validate();
  if (build_map) map.validate();
}

TagSlamPipelineResult track_runs(const std::vector<Run>& runs,
                                 const TagSlamPipelineConfig& config,
                                 const tracking::SlipModel* slip_model) {
  config.validate();
  TagSlamPipelineResult result;
  const auto start = Clock::now();
  for (std::size_t r = 0; r < runs.size(); ++r) {
    RobotOutcome robot;
    robot.name = runs[r].info.robot_description.name + "_" + std::to_string(r);
    robot.track = tracking::track(runs[r], config.tracker, slip_model);
    robot.tracked = tracked_trajectory(robot.track);
    robot.odometry = dead_reckoning_trajectory(robot.track);
    robot.truth = to_trajectory(runs[r].truth);
    robot.odometry_errors = errors_against(robot.odometry, robot.truth);
    robot.tracked_errors = errors_against(robot.tracked, robot.truth);
    result.robots.push_back(std::move(robot));
  }
  result.tracking_seconds = seconds_since(start);
  return result;
}

void correct_runs(const std::vector<Run>& runs,
                  const TagSlamPipelineConfig& config,
                  TagSlamPipelineResult& result) {
  config.validate();
  if (result.robots.size() != runs.size()) {
    throw std::invalid_argument("correct_runs: one tracked robot per run expected");
  }
  std::vector<tags::RobotLog> logs;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const RobotOutcome& robot = result.robots[r];
    logs.push_back({robot.name, robot.tracked, robot.track.tag_passages});
    // The laser loops need the scans and the tracker's pose at each (one per scan).
    if (config.slam.laser_loops.enabled && robot.track.poses.size() == runs[r].scans.size()) {
      logs.back().laser = {robot.track.poses, runs[r].scans,
                           runs[r].info.robot_description.T_robot_laser};
    }
  }
  auto start = Clock::now();
  result.team = tags::run_team_tag_slam(logs, slam_config_for(runs, config.slam));
  result.slam_seconds = seconds_since(start);

  for (std::size_t r = 0; r < runs.size(); ++r) {
    RobotOutcome& robot = result.robots[r];
    robot.corrected = result.team.corrected[r];
    robot.corrected_errors = errors_against(robot.corrected, robot.truth);
  }
  if (runs.empty()) return;
  result.tags_before = tags_at_first_passage(result.team, logs, config.slam.graph);
  result.tag_errors_before = tag_errors(result.tags_before, runs.front().tag_truth);
  result.tag_errors_after = tag_errors(result.team.group_tags.front(), runs.front().tag_truth);
  std::vector<tags::TagPassages> sequences;
  for (const std::size_t r : result.team.groups.front()) sequences.push_back(logs[r].passages);
  result.links = tags::tag_links(sequences);
  result.routes = victim_routes(runs.front(), result.robots.front(), result.team.group_tags.front(),
                                result.links);
  result.map.reset();
  if (config.build_map) {
    start = Clock::now();
    result.map = group_map(runs, result.robots, result.team.groups.front(), config.map);
    result.map_seconds = seconds_since(start);
  }
}

TagSlamPipelineResult run_tag_slam_pipeline(const std::vector<Run>& runs,
                                            const TagSlamPipelineConfig& config,
                                            const tracking::SlipModel* slip_model) {
  TagSlamPipelineResult result = track_runs(runs, config, slip_model);
  correct_runs(runs, config, result);
  return result;
}

}  // namespace rfidslam::experiments
