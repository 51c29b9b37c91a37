// Linear Lu & Milios (DESIGN.md, Kleiner step 7): with orientations known, every edge's error
// is linear in the positions, so minimising sum e^T Omega e over positions is one sparse solve.
//
//   graph::LinearSolveResult r = graph::solve_linear_positions(tag_graph);
//
// Point vertices and pose translations are solved for; pose yaws are held at their current
// values (the "known orientation"). XY-XY graphs (the Kleiner tag graph) are exactly linear.
// Gauge and disconnected graphs are handled as in optimize() (optimizer.hpp).
#pragma once

#include <string>

#include "rfidslam/graph/optimizer.hpp"

namespace rfidslam::graph {

struct LinearSolveResult {
  OptimizeStatus status = OptimizeStatus::kConverged;  ///< kConverged when solved
  bool solved = false;
  double initial_chi2 = 0.0;
  double final_chi2 = 0.0;
  double seconds = 0.0;
  Gauge gauge;
  std::string message;  ///< Why not solved
};

/// Solves for all free positions in place. Throws std::invalid_argument for invalid graphs.
LinearSolveResult solve_linear_positions(
    PoseGraph& graph, LinearSolverType solver = LinearSolverType::kBlockCholesky);

}  // namespace rfidslam::graph
