// Checks before optimising a PoseGraph: finite values and positive-definite information,
// connected components, and the gauge (which vertices are held fixed).
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "rfidslam/graph/pose_graph.hpp"

namespace rfidslam::graph {

/// Throws std::invalid_argument naming the first bad element: no vertices, a non-finite
/// estimate or measurement, or an information matrix that is not symmetric positive definite.
void validate_graph(const PoseGraph& graph);

/// Connected components of the graph (edges of every kind connect their ends).
struct Components {
  std::size_t count = 0;
  std::vector<std::size_t> of_pose;   ///< Component of poses()[k]
  std::vector<std::size_t> of_point;  ///< Component of points()[k]
};
Components connected_components(const PoseGraph& graph);

/// How the gauge freedom is removed.
struct Gauge {
  /// The vertex fixed because the graph had none fixed (the first pose, else the first point).
  std::optional<VertexId> auto_fixed;
  std::size_t components = 0;  ///< Connected components of the graph
  /// Components without a fixed vertex after auto-fixing: the problem is then ill-posed
  /// (the optimisers refuse to solve it and say so).
  std::size_t unanchored_components = 0;
};

/// Chooses the gauge: if no vertex is fixed, the first pose (or, without poses, the first
/// point) is fixed. Does not modify the graph; `is_fixed` tells the effective state.
Gauge choose_gauge(const PoseGraph& graph);

/// True if the vertex is fixed in the graph or is the gauge's auto-fixed vertex.
bool is_fixed(const PoseGraph& graph, const Gauge& gauge, VertexRef ref);

}  // namespace rfidslam::graph
