// The shared benchmark pose graphs: reach g2o's converged chi2 from each file's initial guess,
// and native equals Ceres. Skipped without ../shared.
#include <gtest/gtest.h>

#include <random>

#include "dataset_reference.hpp"
#include "graph_test_util.hpp"
#include "rfidslam/graph/edge_errors.hpp"
#include "rfidslam/graph/optimizer.hpp"
#include "rfidslam/io/graph_io.hpp"
#include "test_support.hpp"

namespace rfidslam::graph {
namespace {

using testing::Reference;

// The small and medium files; city10000 and ais2klinik are in graph_slow_tests.
const Reference kReferences[] = {
    {"posegraph/sesync_intel.g2o", 45.0047},
    {"posegraph/derived/sesync_manhattan_odominit.g2o", 3549.04},
    {"posegraph/derived/sesync_CSAIL_odominit.g2o", 40.5551},
    {"posegraph/carlone_input_M3500_g2o.g2o", 137.913},
    {"posegraph/carlone_input_INTEL_g2o.g2o", 215.830},  // where g2o's and Ceres' LM stall
    {"posegraph/derived/carlone_FR079_P_toro.g2o", 37.5991},
};

class G2oReference : public ::testing::TestWithParam<Reference> {};

TEST_P(G2oReference, EverySolverReachesG2oChi2) {
  testing::expect_every_solver_reaches_g2o_chi2(GetParam());
}

INSTANTIATE_TEST_SUITE_P(Posegraph, G2oReference, ::testing::ValuesIn(kReferences),
                         [](const auto& info) { return "file" + std::to_string(info.index); });

TEST(Datasets, NativeEqualsCeresOnIntel) {
  RFIDSLAM_REQUIRE_DATASET(path, "posegraph/sesync_intel.g2o");
  PoseGraph native = io::read_graph(path);
  PoseGraph ceres = native;
  const OptimizeResult rn = optimize(native, {.function_tolerance = 1e-10});
  const OptimizeResult rc = optimize(ceres, {.backend = Backend::kCeres, .function_tolerance = 1e-10});
  EXPECT_NEAR(rn.initial_chi2, rc.initial_chi2, 1e-9 * rn.initial_chi2);
  EXPECT_NEAR(rn.final_chi2, rc.final_chi2, 1e-6 * rc.final_chi2);
  EXPECT_LT(testing::max_pose_difference(native, ceres), 1e-3);  // metres / radians
}

}  // namespace
}  // namespace rfidslam::graph
