// The graph of tags of Kleiner et al. (2006, Sec. IV): vertices are tags, an edge joins two
// consecutively passed tags with the displacement the tracker measured between them and its
// covariance; passing a known tag again closes a loop (the same vertex is reached twice).
//
// Linear variant (orientation known from the IMU): XY vertices per tag, XY-XY edges
// D_ij = l_j - l_i with covariance C_ij = Sigma_since_previous(xy) + A_i + A_j, where A is the
// antenna covariance of the tag's position under the robot, oriented with the robot's heading
// (small along the heading, large across). Lu & Milios' W (Eq. 5) is then linear in l.
// Non-linear variant (orientation estimated too): an SE(2) vertex per passage, SE(2) edges
// between consecutive passages (relative pose and covariance in the earlier pose's frame), an
// XY vertex per tag and an SE(2)-XY edge from each passage to its tag with the antenna
// covariance in the robot frame.
#pragma once

#include <cstddef>
#include <unordered_map>
#include <vector>

#include "rfidslam/graph/pose_graph.hpp"
#include "rfidslam/tags/laser_loops.hpp"
#include "rfidslam/tags/tag_passage.hpp"

namespace rfidslam::tags {

/// Uncertainty model of the tag graph.
struct TagGraphConfig {
  /// Std. dev. of the tag's position under the antenna along the robot's heading [m]
  /// (Kleiner's antenna is flat and wide across the robot, narrow along it).
  double antenna_along_sigma_m = 0.03;
  double antenna_across_sigma_m = 0.10;  ///< ... and across the heading [m]
  /// Antenna centre in the robot frame: the tag lies there when it is read [m].
  Vec2 antenna_offset_m = Vec2::Zero();
  double min_sigma_m = 0.005;       ///< floor on each displacement std. dev. [m]
  double min_yaw_sigma_rad = 1e-3;  ///< floor on each relative yaw std. dev. [rad]
  /// Throws ConfigError naming the bad fields.
  void validate() const;
};

/// Covariance of a tag's position read by the antenna, in the world frame, for a robot
/// heading `yaw_rad`: R diag(along^2, across^2) R^T.
Cov2 antenna_covariance(double yaw_rad, const TagGraphConfig& config);

/// The graph with the bookkeeping needed to read the solution back.
struct TagGraph {
  graph::PoseGraph graph;
  std::unordered_map<TagId, VertexId> tag_vertex;  ///< the XY vertex of each tag
  std::vector<TagId> tag_order;                    ///< tags in order of first passage
  /// Non-linear variant: the SE(2) vertex of each passage (empty for the linear variant).
  std::vector<VertexId> passage_vertex;
  /// Non-linear variant with laser loops: per sequence, the SE(2) vertex of each keyframe.
  std::vector<std::vector<VertexId>> keyframe_vertex;
  /// ... and the index in graph.pose_edges() of each sequence's laser loop edges, in order.
  std::vector<std::vector<std::size_t>> laser_loop_edges;
  std::size_t loop_closures = 0;  ///< passages of a tag that had been passed before
  std::size_t skipped_edges = 0;  ///< consecutive passages of one tag (no displacement)
};

/// Builds the linear tag graph; the first tag is fixed (gauge). Initial positions are the
/// antenna positions at each tag's first passage.
TagGraph build_linear_tag_graph(const TagPassages& passages, const TagGraphConfig& config);

/// Builds the non-linear graph; the first passage's pose is fixed (gauge).
TagGraph build_nonlinear_tag_graph(const TagPassages& passages, const TagGraphConfig& config);

/// The same for several robots' passage sequences in one frame (team map merging): edges join
/// consecutive passages within each sequence; tags passed by several robots are one vertex.
/// Passage vertices (non-linear) are numbered across the sequences in order.
TagGraph build_linear_tag_graph(const std::vector<TagPassages>& sequences,
                                const TagGraphConfig& config);
TagGraph build_nonlinear_tag_graph(const std::vector<TagPassages>& sequences,
                                   const TagGraphConfig& config);

/// A sequence's laser loops for the non-linear graph (laser_loops.hpp): keyframes in time order,
/// after the sequence's first passage, and the loops between them.
struct SequenceLoops {
  std::vector<LoopKeyframe> keyframes;
  std::vector<LaserLoop> loops;
};

/// The non-linear graph with keyframe vertices between the passages and laser loop edges
/// between keyframes (one SequenceLoops per sequence, or none). The chain of each sequence runs
/// through its passages and keyframes in time order; an edge's covariance is the covariance
/// since the previous passage at its end minus the one at its start carried along (the tracker
/// composes it so, tracking::PoseFilter::covariance_since_tag), clipped to be positive
/// semi-definite. Without keyframes the graph is build_nonlinear_tag_graph's.
TagGraph build_nonlinear_tag_graph(const std::vector<TagPassages>& sequences,
                                   const std::vector<SequenceLoops>& loops,
                                   const TagGraphConfig& config);

}  // namespace rfidslam::tags
