// The shared pose graphs' published g2o cost and the check both dataset test files make of it.
#pragma once

#include <gtest/gtest.h>

#include "rfidslam/graph/edge_errors.hpp"
#include "rfidslam/graph/optimizer.hpp"
#include "rfidslam/io/graph_io.hpp"
#include "test_support.hpp"

namespace rfidslam::graph::testing {

struct Reference {
  const char* path;  ///< below ../shared/datasets
  double g2o_chi2;   ///< g2o Gauss-Newton's converged chi2 (dataset README)
};

/// Every solver, from the file's initial guess, converges to g2o's chi2 or lower, and the chi2 it
/// reports is the graph's.
inline void expect_every_solver_reaches_g2o_chi2(const Reference& reference) {
  RFIDSLAM_REQUIRE_DATASET(path, reference.path);
  const PoseGraph original = io::read_graph(path);
  for (SolverType solver :
       {SolverType::kGaussNewton, SolverType::kLevenbergMarquardt, SolverType::kDogLeg}) {
    PoseGraph g = original;
    const OptimizeResult r = optimize(g, {.solver = solver});
    EXPECT_TRUE(r.converged) << r.message;
    EXPECT_LE(r.final_chi2, reference.g2o_chi2 * (1.0 + 1e-4))
        << "solver " << static_cast<int>(solver) << " after " << r.iterations << " iterations";
    EXPECT_NEAR(r.final_chi2, chi2(g), 1e-9 * r.final_chi2);
  }
}

}  // namespace rfidslam::graph::testing
