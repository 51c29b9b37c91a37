#include "rfidslam/graph/linear_solve.hpp"

#include <chrono>

#include "normal_equations.hpp"
#include "rfidslam/graph/edge_errors.hpp"

namespace rfidslam::graph {

LinearSolveResult solve_linear_positions(PoseGraph& graph, LinearSolverType solver) {
  const auto t0 = std::chrono::steady_clock::now();
  validate_graph(graph);
  LinearSolveResult result;
  result.gauge = choose_gauge(graph);
  if (result.gauge.unanchored_components > 0) {
    result.status = OptimizeStatus::kDisconnected;
    result.message = "graph has " + std::to_string(result.gauge.unanchored_components) +
                     " connected components without a fixed vertex";
    result.initial_chi2 = result.final_chi2 = chi2(graph);
    return result;
  }
  detail::NormalEquations ne(graph, result.gauge, /*translation_only=*/true, RobustKernel{},
                             solver);
  result.initial_chi2 = ne.linearize(graph).chi2;
  if (ne.dimension() == 0) {
    result.status = OptimizeStatus::kNothingToOptimize;
  } else if (!ne.factorize()) {
    result.status = OptimizeStatus::kSingular;
    result.message = "normal equations are singular: some position is under-constrained";
  } else {
    ne.apply(graph, ne.solve(ne.b()));  // e is linear in the positions: one step is exact
  }
  result.solved = result.status == OptimizeStatus::kConverged ||
                  result.status == OptimizeStatus::kNothingToOptimize;
  result.final_chi2 = ne.evaluate(graph).chi2;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace rfidslam::graph
