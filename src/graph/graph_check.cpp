#include "rfidslam/graph/graph_check.hpp"

#include <Eigen/Cholesky>
#include <numeric>
#include <stdexcept>
#include <string>

namespace rfidslam::graph {
namespace {

std::string edge_name(const char* kind, std::size_t k, VertexId a, VertexId b) {
  return std::string(kind) + " edge #" + std::to_string(k) + " (" + std::to_string(a.value) +
         " -> " + std::to_string(b.value) + ")";
}

// What is wrong with an information matrix, or nullptr.
template <typename Matrix>
const char* information_problem(const Matrix& info) {
  if (!info.allFinite()) return "information is not finite";
  const double scale = info.cwiseAbs().maxCoeff();
  if ((info - info.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    return "information is not symmetric";
  }
  const Eigen::LLT<Matrix> llt(info);
  if (scale == 0.0 || llt.info() != Eigen::Success) {
    return "information is not positive definite (singular)";
  }
  return nullptr;
}

// Throws naming the edge (its name is built only then: checking is per edge and cheap).
template <typename Edge, typename Measurement>
void check_edge(const char* kind, std::size_t k, VertexId a, VertexId b, const Measurement& z,
                const Edge& e) {
  const char* problem = z.allFinite() ? information_problem(e.information)
                                      : "measurement is not finite";
  if (problem != nullptr) throw std::invalid_argument(edge_name(kind, k, a, b) + ": " + problem);
}

void check_vertices(const PoseGraph& graph) {
  if (graph.vertex_count() == 0) throw std::invalid_argument("graph has no vertices");
  for (const PoseVertex& v : graph.poses()) {
    if (!v.pose.vector().allFinite()) {
      throw std::invalid_argument("pose " + std::to_string(v.id.value) + " is not finite");
    }
  }
  for (const PointVertex& v : graph.points()) {
    if (!v.position.allFinite()) {
      throw std::invalid_argument("point " + std::to_string(v.id.value) + " is not finite");
    }
  }
}

void check_edges(const PoseGraph& graph) {
  for (std::size_t k = 0; k < graph.pose_edges().size(); ++k) {
    const PoseEdge& e = graph.pose_edges()[k];
    check_edge("pose", k, e.from, e.to, e.measurement.vector(), e);
  }
  for (std::size_t k = 0; k < graph.pose_point_edges().size(); ++k) {
    const PosePointEdge& e = graph.pose_point_edges()[k];
    check_edge("pose-point", k, e.pose, e.point, e.measurement, e);
  }
  for (std::size_t k = 0; k < graph.point_edges().size(); ++k) {
    const PointEdge& e = graph.point_edges()[k];
    check_edge("point", k, e.from, e.to, e.measurement, e);
  }
}

// Union-find over vertex slots: poses first, then points.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) {
    std::iota(parent_.begin(), parent_.end(), std::size_t{0});
  }
  std::size_t find(std::size_t a) {
    while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];
    return a;
  }
  void join(std::size_t a, std::size_t b) { parent_[find(a)] = find(b); }

 private:
  std::vector<std::size_t> parent_;
};

std::size_t slot(const PoseGraph& graph, VertexId id) {
  const VertexRef ref = *graph.find(id);
  return ref.kind == VertexRef::Kind::kPose ? ref.index : graph.poses().size() + ref.index;
}

}  // namespace

void validate_graph(const PoseGraph& graph) {
  check_vertices(graph);
  check_edges(graph);
}

Components connected_components(const PoseGraph& graph) {
  const std::size_t n_poses = graph.poses().size();
  DisjointSets sets(graph.vertex_count());
  for (const PoseEdge& e : graph.pose_edges()) sets.join(slot(graph, e.from), slot(graph, e.to));
  for (const PosePointEdge& e : graph.pose_point_edges()) {
    sets.join(slot(graph, e.pose), slot(graph, e.point));
  }
  for (const PointEdge& e : graph.point_edges()) sets.join(slot(graph, e.from), slot(graph, e.to));
  std::vector<std::size_t> label(graph.vertex_count(), SIZE_MAX);
  Components c;
  c.of_pose.resize(n_poses);
  c.of_point.resize(graph.points().size());
  for (std::size_t s = 0; s < graph.vertex_count(); ++s) {
    std::size_t& l = label[sets.find(s)];
    if (l == SIZE_MAX) l = c.count++;
    if (s < n_poses) {
      c.of_pose[s] = l;
    } else {
      c.of_point[s - n_poses] = l;
    }
  }
  return c;
}

Gauge choose_gauge(const PoseGraph& graph) {
  Gauge gauge;
  const bool any_fixed =
      std::any_of(graph.poses().begin(), graph.poses().end(), [](auto& v) { return v.fixed; }) ||
      std::any_of(graph.points().begin(), graph.points().end(), [](auto& v) { return v.fixed; });
  if (!any_fixed && !graph.poses().empty()) gauge.auto_fixed = graph.poses().front().id;
  if (!any_fixed && graph.poses().empty() && !graph.points().empty()) {
    gauge.auto_fixed = graph.points().front().id;
  }
  const Components c = connected_components(graph);
  gauge.components = c.count;
  std::vector<bool> anchored(c.count, false);
  for (std::size_t k = 0; k < graph.poses().size(); ++k) {
    if (is_fixed(graph, gauge, {VertexRef::Kind::kPose, k})) anchored[c.of_pose[k]] = true;
  }
  for (std::size_t k = 0; k < graph.points().size(); ++k) {
    if (is_fixed(graph, gauge, {VertexRef::Kind::kPoint, k})) anchored[c.of_point[k]] = true;
  }
  gauge.unanchored_components =
      static_cast<std::size_t>(std::count(anchored.begin(), anchored.end(), false));
  return gauge;
}

bool is_fixed(const PoseGraph& graph, const Gauge& gauge, VertexRef ref) {
  const bool pose = ref.kind == VertexRef::Kind::kPose;
  const VertexId id = pose ? graph.poses()[ref.index].id : graph.points()[ref.index].id;
  const bool fixed = pose ? graph.poses()[ref.index].fixed : graph.points()[ref.index].fixed;
  return fixed || (gauge.auto_fixed && *gauge.auto_fixed == id);
}

}  // namespace rfidslam::graph
