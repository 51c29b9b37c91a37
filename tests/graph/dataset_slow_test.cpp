// The two largest shared pose graphs (city10000, ais2klinik): g2o's chi2 from the file's initial
// guess with every solver, converged, where g2o's own Levenberg-Marquardt stalls; DCS against 10 % false
// loop closures on M3500 and intel, DCS and GNC. Label graph_slow_tests.
#include <gtest/gtest.h>

#include <iostream>
#include <string>

#include "dataset_reference.hpp"
#include "graph_test_util.hpp"
#include "rfidslam/graph/edge_errors.hpp"
#include "rfidslam/graph/optimizer.hpp"
#include "rfidslam/io/graph_io.hpp"
#include "test_support.hpp"

namespace rfidslam::graph {
namespace {

using testing::Reference;

class LargeG2oReference : public ::testing::TestWithParam<Reference> {};

TEST_P(LargeG2oReference, EverySolverReachesG2oChi2) {
  testing::expect_every_solver_reaches_g2o_chi2(GetParam());
}

INSTANTIATE_TEST_SUITE_P(Posegraph, LargeG2oReference,
                         ::testing::Values(Reference{"posegraph/sesync_city10000.g2o", 511.985},
                                           Reference{"posegraph/sesync_ais2klinik.g2o", 172.816}),
                         [](const auto& info) { return info.index == 0 ? "city10000" : "ais2klinik"; });

/// chi2 of the clean graph's edges at the estimate of `solved` (same vertices).
double clean_chi2_at(const PoseGraph& clean, const PoseGraph& solved) {
  PoseGraph g = clean;
  g.poses() = solved.poses();
  return chi2(g);
}

class FalseLoops : public ::testing::TestWithParam<const char*> {};

TEST_P(FalseLoops, DcsAndGncStayWithinFivePercentOfCleanSolution) {
  RFIDSLAM_REQUIRE_DATASET(path, GetParam());
  const PoseGraph original = io::read_graph(path);
  PoseGraph clean = original;
  ASSERT_TRUE(optimize(clean).converged);
  const double clean_chi2 = chi2(clean);
  const PoseGraph corrupted = testing::with_false_loops(original, 41);

  // DCS with phi 1 as in its paper; GNC with c2 = 11.34 (chi-square, 3 dof, 99 %). Both on
  // loop closures only.
  for (const RobustKernel kernel : {RobustKernel{RobustKernelType::kDcs, 1.0, true},
                                    RobustKernel{RobustKernelType::kGnc, 11.34, true}}) {
    PoseGraph robust = corrupted;
    const OptimizeResult r = optimize(robust, {.robust = kernel});
    EXPECT_TRUE(r.converged) << r.message;
    // Without ground truth the clean optimum is the reference trajectory: the robust solution
    // must fit the clean edges within 5 % of the clean chi2 and lie within 1 % of the
    // trajectory's size of it.
    const double robust_chi2 = clean_chi2_at(original, robust);
    const double robust_ate = testing::rms_translation_difference(robust, clean);
    EXPECT_LE(robust_chi2, 1.05 * clean_chi2) << to_string(kernel.type);
    EXPECT_LE(robust_ate, 0.01 * testing::rms_extent(clean)) << to_string(kernel.type);
    RecordProperty(std::string(to_string(kernel.type)) + "_rms_m", std::to_string(robust_ate));
    std::cout << GetParam() << ": clean chi2 " << clean_chi2 << " (extent "
              << testing::rms_extent(clean) << " m), " << to_string(kernel.type) << " "
              << robust_chi2 << " (RMS deviation " << robust_ate << " m, " << r.iterations
              << " iterations, " << r.seconds << " s" << (r.gnc_kept_dcs ? ", kept DCS" : "")
              << ")\n";
  }

  PoseGraph plain = corrupted;  // the check can fail: without a kernel the solution is ruined
  optimize(plain, {.max_iterations = 20});  // it never converges well; 20 steps show enough
  EXPECT_GT(clean_chi2_at(original, plain), 2.0 * clean_chi2);
  std::cout << GetParam() << ": plain " << clean_chi2_at(original, plain) << " (RMS deviation "
            << testing::rms_translation_difference(plain, clean) << " m)\n";
}

INSTANTIATE_TEST_SUITE_P(Posegraph, FalseLoops,
                         ::testing::Values("posegraph/carlone_input_M3500_g2o.g2o",
                                           "posegraph/sesync_intel.g2o"),
                         [](const auto& info) { return info.index == 0 ? "M3500" : "intel"; });

}  // namespace
}  // namespace rfidslam::graph
