// PoseGraph: SE(2) pose vertices, XY point vertices (tags, landmarks) and the edges between
// them, each with its information matrix. The data model shared by the optimisers and io.
#pragma once

#include <cstddef>
#include <optional>
#include <unordered_map>
#include <vector>

#include "rfidslam/core/ids.hpp"
#include "rfidslam/core/pose2.hpp"
#include "rfidslam/core/types.hpp"

namespace rfidslam::graph {

/// A robot pose (g2o VERTEX_SE2).
struct PoseVertex {
  VertexId id;
  Pose2 pose;
  bool fixed = false;
};

/// A point: a tag or landmark position in the world frame (g2o VERTEX_XY).
struct PointVertex {
  VertexId id;
  Vec2 position = Vec2::Zero();
  bool fixed = false;
};

/// Relative pose of `to` in the frame of `from` (g2o EDGE_SE2): e = log(Z^-1 X_from^-1 X_to).
struct PoseEdge {
  VertexId from;
  VertexId to;
  Pose2 measurement;
  Info3 information = Info3::Identity();
};

/// True for an odometry edge: a sequential pose edge i -> i + 1 (what odometry_exempt spares).
inline bool is_sequential(const PoseEdge& e) { return e.to.value == e.from.value + 1; }

/// Position of a point in the frame of a pose (g2o EDGE_SE2_XY): e = X^-1 p - z.
struct PosePointEdge {
  VertexId pose;
  VertexId point;
  Vec2 measurement = Vec2::Zero();
  Info2 information = Info2::Identity();
};

/// Displacement between two points in the world frame, e = (p_to - p_from) - z
/// (the Kleiner tag graph with known orientation: Lu & Milios' linear case).
struct PointEdge {
  VertexId from;
  VertexId to;
  Vec2 measurement = Vec2::Zero();
  Info2 information = Info2::Identity();
};

/// Where a vertex id lives: which list and which index.
struct VertexRef {
  enum class Kind { kPose, kPoint };
  Kind kind = Kind::kPose;
  std::size_t index = 0;
};

/// A graph of poses and points. Ids are unique across both kinds (as in g2o).
class PoseGraph {
 public:
  /// Adds a vertex; throws std::invalid_argument if the id is taken.
  void add_pose(const PoseVertex& v);
  void add_point(const PointVertex& v);
  /// Adds an edge; throws std::invalid_argument if an end is missing or of the wrong kind.
  void add_edge(const PoseEdge& e);
  void add_edge(const PosePointEdge& e);
  void add_edge(const PointEdge& e);

  std::optional<VertexRef> find(VertexId id) const;
  /// Marks a vertex fixed (gauge); throws std::invalid_argument for an unknown id.
  void set_fixed(VertexId id, bool fixed = true);

  const std::vector<PoseVertex>& poses() const { return poses_; }
  const std::vector<PointVertex>& points() const { return points_; }
  std::vector<PoseVertex>& poses() { return poses_; }
  std::vector<PointVertex>& points() { return points_; }
  const std::vector<PoseEdge>& pose_edges() const { return pose_edges_; }
  const std::vector<PosePointEdge>& pose_point_edges() const { return pose_point_edges_; }
  const std::vector<PointEdge>& point_edges() const { return point_edges_; }

  std::size_t vertex_count() const { return poses_.size() + points_.size(); }
  std::size_t edge_count() const {
    return pose_edges_.size() + pose_point_edges_.size() + point_edges_.size();
  }

  const PoseVertex& pose(VertexId id) const;
  const PointVertex& point(VertexId id) const;

 private:
  void require(VertexId id, VertexRef::Kind kind, const char* what) const;

  std::vector<PoseVertex> poses_;
  std::vector<PointVertex> points_;
  std::vector<PoseEdge> pose_edges_;
  std::vector<PosePointEdge> pose_point_edges_;
  std::vector<PointEdge> point_edges_;
  std::unordered_map<VertexId, VertexRef> index_;
};

}  // namespace rfidslam::graph
