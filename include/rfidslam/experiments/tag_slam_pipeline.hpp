// The whole RFID tag SLAM of Kleiner et al. (2006) on recorded runs: track each run (EKF with
// slip detector and scan matching), build and optimise the tag graph (several runs are merged
// through shared tags), correct the trajectories, rebuild the occupancy map, and measure
// everything against ground truth when the runs carry it. Used by `rfidslam slam tags`, the
// demo and the kleiner-* experiments.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rfidslam/core/trajectory.hpp"
#include "rfidslam/eval/ate.hpp"
#include "rfidslam/mapping/map_builder.hpp"
#include "rfidslam/tags/routes.hpp"
#include "rfidslam/tags/team.hpp"
#include "rfidslam/tracking/tracker.hpp"

namespace rfidslam::experiments {

/// The pipeline's tracker: each robot's track starts at (0, 0, first IMU yaw)
/// (tracking::TrackerConfig::heading_from_imu): the IMU's yaw is absolute (compass referenced,
/// as Kleiner's), so robots that started anywhere share the orientation of their frames and the
/// tags that tie them need only give the translations (the linear merge).
inline tracking::TrackerConfig pipeline_tracker_config() {
  tracking::TrackerConfig config;
  config.heading_from_imu = true;
  return config;
}

struct TagSlamPipelineConfig {
  tracking::TrackerConfig tracker = pipeline_tracker_config();
  tags::TagSlamConfig slam;
  bool build_map = true;
  mapping::MapBuildConfig map;
  void validate() const;
};

/// Errors of one trajectory against ground truth after rigid alignment.
struct TrajectoryErrors {
  eval::ErrorStats position_m;
  eval::ErrorStats heading_deg;
  double final_position_m = 0.0;  ///< at the last node, aligned
};

/// Errors of estimated tag positions against the world's tags (after rigid alignment).
struct TagErrors {
  eval::ErrorStats position_m;
  std::size_t tags_matched = 0;
};

/// One robot: its tracking, and the three trajectories in its group's frame.
struct RobotOutcome {
  std::string name;
  tracking::TrackResult track;
  Trajectory odometry;   ///< dead reckoning (wheel or log odometry)
  Trajectory tracked;    ///< EKF
  Trajectory corrected;  ///< after tag SLAM
  Trajectory truth;      ///< empty when the run has none
  std::optional<TrajectoryErrors> odometry_errors;
  std::optional<TrajectoryErrors> tracked_errors;
  std::optional<TrajectoryErrors> corrected_errors;
};

/// A route along tags from a robot's start to a victim (when victims are known).
struct VictimRoute {
  std::uint32_t victim = 0;
  tags::Route route;
};

struct TagSlamPipelineResult {
  std::vector<RobotOutcome> robots;
  tags::TeamSlamResult team;
  std::vector<tags::TagEstimate> tags_before;  ///< group 0: each tag at its first passage
  std::optional<TagErrors> tag_errors_before;
  std::optional<TagErrors> tag_errors_after;
  std::optional<mapping::BuiltMap> map;  ///< group 0, from the corrected trajectories
  std::vector<VictimRoute> routes;
  std::vector<tags::TagLink> links;
  double tracking_seconds = 0.0;
  double slam_seconds = 0.0;  ///< graph building, optimisation and correction
  double map_seconds = 0.0;
};

/// The pipeline's first half: tracks every run (robots, their odometry and tracked
/// trajectories and errors, tracking_seconds). slip_model may be null.
TagSlamPipelineResult track_runs(const std::vector<Run>& runs,
                                 const TagSlamPipelineConfig& config,
                                 const tracking::SlipModel* slip_model = nullptr);

/// The pipeline's second half on a track_runs result of the same runs: tag SLAM (config.slam,
/// so one tracking can be corrected with both variants), corrected trajectories and their
/// errors, tag errors, routes and the map. Replaces what an earlier call filled in.
void correct_runs(const std::vector<Run>& runs,
                  const TagSlamPipelineConfig& config,
                  TagSlamPipelineResult& result);

/// Runs the pipeline (track_runs, then correct_runs). slip_model may be null. Throws
/// std::invalid_argument for runs the tracker cannot use and ConfigError for a bad config;
/// degenerate runs (no tags, no loop, no shared tags) come back with notes in result.team.notes.
TagSlamPipelineResult run_tag_slam_pipeline(const std::vector<Run>& runs,
                                            const TagSlamPipelineConfig& config,
                                            const tracking::SlipModel* slip_model = nullptr);

}  // namespace rfidslam::experiments
