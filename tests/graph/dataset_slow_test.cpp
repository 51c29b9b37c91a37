// The two largest shared pose graphs (city10000, ais2klinik): g2o's chi2 from the file's initial
// guess with every solver, converged, where g2o's own Levenberg-Marquardt stalls; DCS against 10 % false
// loop closures on M3500 and intel. Label graph_slow_tests.
#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "graph_test_util.hpp"
#include "rfidslam/graph/edge_errors.hpp"
#include "rfidslam/graph/optimizer.hpp"
#include "rfidslam/io/graph_io.hpp"
#include "test_support.hpp"

namespace rfidslam::graph {
namespace {

struct Reference {
  const char* path;
  double g2o_chi2;
};

class LargeG2oReference : public ::testing::TestWithParam<Reference> {};

TEST_P(LargeG2oReference, EverySolverReachesG2oChi2) {
  RFIDSLAM_REQUIRE_DATASET(path, GetParam().path);
  const PoseGraph original = io::read_graph(path);
  for (SolverType solver :
       {SolverType::kGaussNewton, SolverType::kLevenbergMarquardt, SolverType::kDogLeg}) {
    PoseGraph g = original;
    const OptimizeResult r = optimize(g, {.solver = solver});
    EXPECT_TRUE(r.converged) << r.message;
    EXPECT_LE(r.final_chi2, GetParam().g2o_chi2 * (1.0 + 1e-4))
        << "solver " << static_cast<int>(solver) << " after " << r.iterations << " iterations";
  }
}

INSTANTIATE_TEST_SUITE_P(Posegraph, LargeG2oReference,
                         ::testing::Values(Reference{"posegraph/sesync_city10000.g2o", 511.985},
                                           Reference{"posegraph/sesync_ais2klinik.g2o", 172.816}),
                         [](const auto& info) { return info.index == 0 ? "city10000" : "ais2klinik"; });

/// Adds 10 % false loop closures: random pose pairs more than one apart, random relative poses
/// within 5 m, with the information of an existing loop closure (as in Vertigo's benchmarks).
PoseGraph with_false_loops(const PoseGraph& clean, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, clean.poses().size() - 1);
  std::uniform_real_distribution<double> offset(-5.0, 5.0);
  std::uniform_real_distribution<double> yaw(-kPi, kPi);
  Info3 loop_info = clean.pose_edges().back().information;
  for (const PoseEdge& e : clean.pose_edges()) {
    if (e.to.value != e.from.value + 1) loop_info = e.information;
  }
  PoseGraph g = clean;
  const std::size_t count = clean.pose_edges().size() / 10;
  for (std::size_t k = 0; k < count;) {
    const std::size_t i = pick(rng);
    const std::size_t j = pick(rng);
    if ((i > j ? i - j : j - i) <= 1) continue;
    g.add_edge(PoseEdge{clean.poses()[i].id, clean.poses()[j].id,
                        Pose2(offset(rng), offset(rng), yaw(rng)), loop_info});
    ++k;
  }
  return g;
}

/// chi2 of the clean graph's edges at the estimate of `solved` (same vertices).
double clean_chi2_at(const PoseGraph& clean, const PoseGraph& solved) {
  PoseGraph g = clean;
  g.poses() = solved.poses();
  return chi2(g);
}

class FalseLoops : public ::testing::TestWithParam<const char*> {};

TEST_P(FalseLoops, DcsStaysWithinFivePercentOfCleanSolution) {
  RFIDSLAM_REQUIRE_DATASET(path, GetParam());
  const PoseGraph original = io::read_graph(path);
  PoseGraph clean = original;
  ASSERT_TRUE(optimize(clean).converged);
  const double clean_chi2 = chi2(clean);
  const PoseGraph corrupted = with_false_loops(original, 41);

  PoseGraph robust = corrupted;
  const OptimizeResult r =
      optimize(robust, {.robust = {RobustKernelType::kDcs, 1.0, /*odometry_exempt=*/true}});
  EXPECT_TRUE(r.converged) << r.message;
  const double robust_chi2 = clean_chi2_at(original, robust);
  const double robust_ate = testing::rms_translation_difference(robust, clean);
  EXPECT_LE(robust_chi2, 1.05 * clean_chi2);

  PoseGraph plain = corrupted;  // the check can fail: without a kernel the solution is ruined
  optimize(plain, {.max_iterations = 20});  // it never converges well; 20 steps show enough
  EXPECT_GT(clean_chi2_at(original, plain), 2.0 * clean_chi2);
  RecordProperty("robust_rms_m", std::to_string(robust_ate));
  std::cout << GetParam() << ": clean chi2 " << clean_chi2 << ", DCS " << robust_chi2
            << " (RMS deviation " << robust_ate << " m), plain " << clean_chi2_at(original, plain)
            << " (RMS deviation " << testing::rms_translation_difference(plain, clean) << " m)\n";
}

INSTANTIATE_TEST_SUITE_P(Posegraph, FalseLoops,
                         ::testing::Values("posegraph/carlone_input_M3500_g2o.g2o",
                                           "posegraph/sesync_intel.g2o"),
                         [](const auto& info) { return info.index == 0 ? "M3500" : "intel"; });

}  // namespace
}  // namespace rfidslam::graph
