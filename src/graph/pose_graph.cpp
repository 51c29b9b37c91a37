#include "rfidslam/graph/pose_graph.hpp"

#include <stdexcept>
#include <string>

namespace rfidslam::graph {
namespace {

std::string id_text(VertexId id) { return std::to_string(id.value); }

}  // namespace

void PoseGraph::add_pose(const PoseVertex& v) {
  if (index_.contains(v.id)) throw std::invalid_argument("duplicate vertex id " + id_text(v.id));
  index_[v.id] = {VertexRef::Kind::kPose, poses_.size()};
  poses_.push_back(v);
}

void PoseGraph::add_point(const PointVertex& v) {
  if (index_.contains(v.id)) throw std::invalid_argument("duplicate vertex id " + id_text(v.id));
  index_[v.id] = {VertexRef::Kind::kPoint, points_.size()};
  points_.push_back(v);
}

void PoseGraph::require(VertexId id, VertexRef::Kind kind, const char* what) const {
  const auto it = index_.find(id);
  if (it == index_.end()) {
    throw std::invalid_argument(std::string(what) + " refers to missing vertex " + id_text(id));
  }
  if (it->second.kind != kind) {
    throw std::invalid_argument(std::string(what) + " refers to vertex " + id_text(id) +
                                " of the wrong kind");
  }
}

void PoseGraph::add_edge(const PoseEdge& e) {
  require(e.from, VertexRef::Kind::kPose, "pose edge");
  require(e.to, VertexRef::Kind::kPose, "pose edge");
  pose_edges_.push_back(e);
}

void PoseGraph::add_edge(const PosePointEdge& e) {
  require(e.pose, VertexRef::Kind::kPose, "pose-point edge");
  require(e.point, VertexRef::Kind::kPoint, "pose-point edge");
  pose_point_edges_.push_back(e);
}

void PoseGraph::add_edge(const PointEdge& e) {
  require(e.from, VertexRef::Kind::kPoint, "point edge");
  require(e.to, VertexRef::Kind::kPoint, "point edge");
  point_edges_.push_back(e);
}

std::optional<VertexRef> PoseGraph::find(VertexId id) const {
  const auto it = index_.find(id);
  if (it == index_.end()) return std::nullopt;
  return it->second;
}

void PoseGraph::set_fixed(VertexId id, bool fixed) {
  const auto ref = find(id);
  if (!ref) throw std::invalid_argument("set_fixed: unknown vertex " + id_text(id));
  if (ref->kind == VertexRef::Kind::kPose) {
    poses_[ref->index].fixed = fixed;
  } else {
    points_[ref->index].fixed = fixed;
  }
}

const PoseVertex& PoseGraph::pose(VertexId id) const {
  require(id, VertexRef::Kind::kPose, "pose lookup");
  return poses_[index_.at(id).index];
}

const PointVertex& PoseGraph::point(VertexId id) const {
  require(id, VertexRef::Kind::kPoint, "point lookup");
  return points_[index_.at(id).index];
}

}  // namespace rfidslam::graph
