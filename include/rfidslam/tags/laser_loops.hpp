// Loop closures from the laser (beyond Kleiner et al. 2006, whose graph closes loops only at
// re-detected tags): the robot revisits places without passing a tag again. A scan at a
// revisit, matched against the scans of the earlier visit, gives the relative pose between two
// points of the trajectory, independent of the odometry between them.
//
// Steps (find_laser_loops): keyframes every node_spacing_m of tracked travel after the first
// tag passage; a revisit is a keyframe whose corrected (tag-SLAM) pose lies within
// revisit_radius_m of an earlier keyframe's, at least min_travel_m of travel later (the nearest
// such keyframe); the revisit's scan is matched against a map of the earlier visit's scans (those
// within map_span_m of travel of it, placed by the tracked poses, which are locally accurate),
// starting from the corrected relative pose; a match is accepted when its score reaches
// min_score and it passes the chi^2 gate against the corrected estimate (passes_loop_gate). The
// accepted loops become SE(2) edges between keyframe vertices of the non-linear tag graph
// (build_nonlinear_tag_graph with keyframes), which is re-optimised; loops whose residual then
// exceeds the gate are dropped and the graph is solved once more (run_team_tag_slam).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "rfidslam/core/angle.hpp"
#include "rfidslam/core/gaussian.hpp"
#include "rfidslam/core/run_data.hpp"
#include "rfidslam/tags/tag_passage.hpp"
#include "rfidslam/tracking/scan_matcher.hpp"

namespace rfidslam::tags {

/// Settings of the laser loops (off by default).
struct LaserLoopConfig {
  bool enabled = false;
  double node_spacing_m = 1.0;    ///< a keyframe every this much tracked travel
  double revisit_radius_m = 1.0;  ///< corrected keyframes nearer than this are a revisit ...
  double min_travel_m = 5.0;      ///< ... when the robot travelled at least this between them
  double map_span_m = 2.0;        ///< the earlier visit's map: scans within +- this travel
  double map_scan_spacing_m = 0.25;  ///< ... one scan per this much travel
  /// The matcher (its window is searched in full around the corrected estimate).
  tracking::ScanMatcherConfig matcher = default_matcher();
  double min_score = 0.7;  ///< mean likelihood of an accepted loop match, in [0, 1]
  /// Gate: squared Mahalanobis distance of the match to the corrected relative pose (3 dof;
  /// 16.27 = 99.9 %), with the match's covariance plus the estimate's below.
  double gate_chi2 = 16.27;
  double estimate_sigma_m = 0.3;  ///< std of the corrected relative pose, x and y [m]
  double estimate_sigma_yaw_rad = deg_to_rad(3.0);  ///< ... and yaw [rad]
  /// The loop edge's covariance covers the match's and at least these (the match's Hessian
  /// alone is over-confident, docs/tags.md session 8).
  double edge_sigma_m = 0.03;
  double edge_sigma_yaw_rad = deg_to_rad(1.0);

  static tracking::ScanMatcherConfig default_matcher() {
    tracking::ScanMatcherConfig m;
    m.search_linear_m = 0.5;
    m.search_angular_rad = deg_to_rad(10.0);
    m.window_sigmas = 0.0;
    return m;
  }
  /// Throws ConfigError naming the bad fields.
  void validate() const;
};

/// What a robot's laser gives the loops: the tracker's estimate at each scan (with the
/// covariance since the last tag passage, tracking::TrackedPose) and the scans, same order.
struct LaserLog {
  std::vector<tracking::TrackedPose> poses;
  std::span<const LaserScan> scans;  ///< not owned: the run's scans
  Pose2 T_robot_laser;
  bool empty() const { return poses.empty() || poses.size() != scans.size(); }
};

/// A keyframe vertex between tag passages: the tracked pose at a scan and the covariance of
/// the motion since the previous passage.
struct LoopKeyframe {
  double t_s = 0.0;
  Pose2 tracked;
  Cov3 cov_since_tag = Cov3::Zero();
};

/// One accepted loop: keyframes `from` (earlier) and `to` (indices into the keyframes), the
/// matched pose of `to` in the frame of `from` with the edge covariance, and the evidence.
struct LaserLoop {
  std::size_t from = 0;
  std::size_t to = 0;
  PoseWithCovariance relative;
  double score = 0.0;
  double gate_chi2 = 0.0;  ///< squared Mahalanobis distance to the corrected estimate
};

struct LaserLoopResult {
  std::vector<LoopKeyframe> keyframes;  ///< those the loops use, in time order
  std::vector<LaserLoop> loops;
  std::size_t candidates = 0;     ///< revisits matched
  std::size_t low_score = 0;      ///< ... rejected by the score (or no match)
  std::size_t gated = 0;          ///< ... rejected by the gate
};

/// Squared Mahalanobis distance of a loop match (pose of `to` in the frame of `from`, with
/// covariance) to the corrected estimate of the same relative pose, whose covariance is
/// diag(estimate_sigma_m^2, estimate_sigma_m^2, estimate_sigma_yaw_rad^2).
double loop_gate_chi2(const Pose2& estimate, const PoseWithCovariance& match,
                      const LaserLoopConfig& config);
/// True when loop_gate_chi2 is within config.gate_chi2.
bool passes_loop_gate(const Pose2& estimate, const PoseWithCovariance& match,
                      const LaserLoopConfig& config);

/// The laser loops of one robot: `corrected` is its tag-SLAM trajectory (in the frame of
/// `passages`, which the laser log's poses share), `passages` its tag passages. Throws
/// ConfigError for a bad config and std::invalid_argument for a laser log whose poses and scans
/// differ in number.
LaserLoopResult find_laser_loops(const LaserLog& laser, const TagPassages& passages,
                                 const std::vector<StampedPose>& corrected,
                                 const LaserLoopConfig& config);

}  // namespace rfidslam::tags
