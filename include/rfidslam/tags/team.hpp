// Team map merging through shared tags: runs of several robots that started at unknown places
// and times (possibly of different teams) are joined into one consistent tag map. Tags have
// world-unique IDs, so a tag passed by two robots ties their maps together (Kleiner et al.
// 2006, Sec. I); robots that share no tag with the others form a separate map, and the
// result says so.
//
// Frames: as in the paper, the robots' IMUs are compass-based, so their frames differ by a
// translation only. Each robot's frame is first moved onto the group's first robot by the
// mean offset of the tags they share (breadth-first over robots), then one graph of all
// passages is optimised (linear or non-linear variant) and every trajectory corrected.
//
// With TagSlamConfig::laser_loops on, the loops of each robot's laser (laser_loops.hpp) are then
// found on those corrected trajectories and the group is solved again as a non-linear graph with
// keyframe vertices and the loop edges (whatever the variant); loop edges whose residual
// chi^2 then exceeds the gate are dropped and it is solved once more. The trajectories are
// corrected from the passages and the keyframes.
#pragma once

#include <string>
#include <vector>

#include "rfidslam/tags/tag_slam.hpp"

namespace rfidslam::tags {

/// One robot's tracked trajectory and tag passages, in its own frame.
struct RobotLog {
  std::string name;
  std::vector<StampedPose> tracked;
  TagPassages passages;
  /// The scans and the tracker's pose at each, for TagSlamConfig::laser_loops (empty: none).
  LaserLog laser;
};

/// What the laser loops did in one group (TagSlamConfig::laser_loops).
struct LaserLoopSummary {
  std::size_t candidates = 0;  ///< revisits matched
  std::size_t low_score = 0;   ///< rejected by the match score
  std::size_t gated = 0;       ///< rejected by the gate against the corrected estimate
  std::size_t accepted = 0;    ///< loop edges in the final graph
  std::size_t dropped = 0;     ///< accepted, then dropped for their residual after optimising
};

struct TeamSlamResult {
  /// Robots tied together by shared tags: indices into the input, the first is the group's
  /// frame. Groups are ordered by their first robot.
  std::vector<std::vector<std::size_t>> groups;
  std::vector<std::size_t> group_of_robot;
  std::vector<Vec2> initial_offset;  ///< per robot: its frame's origin in its group's frame
  /// Per group: the tags and the solve (see TagSlamResult); the trajectories are per robot.
  std::vector<std::vector<TagEstimate>> group_tags;
  std::vector<SolveSummary> group_solve;
  std::vector<TagGraph> group_graphs;               ///< per group, holding the optimised estimate
  std::vector<LaserLoopSummary> group_laser_loops;  ///< per group (zeros when off)
  std::vector<std::vector<StampedPose>> corrected;  ///< per robot, in its group's frame
  std::vector<std::string> notes;
};

/// Merges the robots' runs. Never throws for degenerate input (robots without tags, no shared
/// tags): the notes say what happened. Throws ConfigError for an invalid config.
TeamSlamResult run_team_tag_slam(const std::vector<RobotLog>& robots, const TagSlamConfig& config);

}  // namespace rfidslam::tags
