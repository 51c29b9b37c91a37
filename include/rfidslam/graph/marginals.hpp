// Marginal covariances of selected vertices at the current estimate (e.g. tag uncertainty
// ellipses): the blocks of H^-1, H = J^T Omega J with the gauge of optimize().
//
//   std::vector<graph::Marginal> m = graph::marginal_covariances(graph, {VertexId{7}});
#pragma once

#include <Eigen/Core>
#include <vector>

#include "rfidslam/graph/pose_graph.hpp"

namespace rfidslam::graph {

struct Marginal {
  VertexId id;
  /// 3x3 over (x, y, yaw) for a pose, 2x2 over (x, y) for a point; zero for fixed vertices.
  Eigen::MatrixXd covariance;
};

/// One marginal per requested id, in order. Throws std::invalid_argument for an unknown id,
/// an invalid or disconnected graph, and std::runtime_error when H is singular.
/// Cost: one factorisation plus one solve per requested variable.
std::vector<Marginal> marginal_covariances(const PoseGraph& graph,
                                           const std::vector<VertexId>& ids);

}  // namespace rfidslam::graph
