// Native solvers: closed-form graphs, gauge, disconnected and singular graphs, robust kernels,
// agreement between GN, LM, dog-leg and the Ceres back end.
#include "rfidslam/graph/optimizer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "graph_test_util.hpp"
#include "rfidslam/core/errors.hpp"
#include "rfidslam/graph/edge_errors.hpp"
#include "test_support.hpp"

namespace rfidslam::graph {
namespace {

using testing::add_landmarks;
using testing::max_pose_difference;
using testing::three_pose_line;

constexpr SolverType kSolvers[] = {SolverType::kGaussNewton, SolverType::kLevenbergMarquardt,
                                   SolverType::kDogLeg};

SyntheticGraph small_world(std::uint64_t seed, std::size_t poses = 200) {
  std::mt19937_64 rng(seed);
  SyntheticGraph s = make_grid_world({.poses = poses, .loop_probability = 0.6}, rng);
  add_landmarks(s, 10, rng);
  return s;
}

TEST(Optimize, ThreePoseLineReachesClosedForm) {
  for (SolverType solver : kSolvers) {
    PoseGraph g = three_pose_line();
    const OptimizeResult r = optimize(g, {.solver = solver});
    ASSERT_TRUE(r.converged) << r.message;
    EXPECT_POSE_NEAR(g.poses()[0].pose, Pose2(0, 0, 0), 1e-12);
    EXPECT_POSE_NEAR(g.poses()[1].pose, Pose2(1.1, 0, 0), 1e-6);
    EXPECT_POSE_NEAR(g.poses()[2].pose, Pose2(2.2, 0, 0), 1e-6);
    EXPECT_NEAR(r.final_chi2, 3 * 0.01, 1e-9);  // each edge off by 0.1 m
    ASSERT_TRUE(r.gauge.auto_fixed.has_value());
    EXPECT_EQ(*r.gauge.auto_fixed, VertexId{0});
    EXPECT_GT(r.initial_chi2, r.final_chi2);
    EXPECT_EQ(static_cast<int>(r.log.size()), r.iterations);
  }
}

// A heavily damped LM step is tiny and decreases the cost by less than the function tolerance;
// that is not convergence (LM used to stop there, at iteration 1, far from the optimum).
TEST(Optimize, HeavilyDampedLmDoesNotStopEarly) {
  for (LmDamping damping : {LmDamping::kMarquardt, LmDamping::kLevenberg}) {
    PoseGraph g = three_pose_line();
    const OptimizeResult r = optimize(
        g, {.solver = SolverType::kLevenbergMarquardt, .initial_lambda = 1e8, .lm_damping = damping});
    ASSERT_TRUE(r.converged) << r.message;
    EXPECT_NEAR(r.final_chi2, 3 * 0.01, 1e-9);
    EXPECT_GT(r.iterations, 1);
  }
}

TEST(Optimize, SolversAgreeOnMixedGraph) {
  SyntheticGraph s = small_world(11);
  ASSERT_FALSE(s.graph.pose_point_edges().empty());
  PoseGraph gn = s.graph;
  const OptimizeResult r_gn = optimize(gn, {.solver = SolverType::kGaussNewton});
  ASSERT_TRUE(r_gn.converged) << r_gn.message;
  for (SolverType solver : {SolverType::kLevenbergMarquardt, SolverType::kDogLeg}) {
    PoseGraph g = s.graph;
    const OptimizeResult r = optimize(g, {.solver = solver});
    ASSERT_TRUE(r.converged) << r.message;
    EXPECT_NEAR(r.final_chi2, r_gn.final_chi2, 1e-6 * r_gn.final_chi2);
    EXPECT_LT(max_pose_difference(g, gn), 1e-5);
  }
}

TEST(Optimize, NativeEqualsCeres) {
  SyntheticGraph s = small_world(12);
  for (SolverType solver : kSolvers) {
    PoseGraph native = s.graph;
    PoseGraph ceres = s.graph;
    const OptimizeResult rn = optimize(native, {.solver = solver, .function_tolerance = 1e-10});
    const OptimizeResult rc = optimize(
        ceres, {.solver = solver, .backend = Backend::kCeres, .function_tolerance = 1e-10});
    ASSERT_TRUE(rn.converged) << rn.message;
    ASSERT_TRUE(rc.converged) << rc.message;
    EXPECT_NEAR(rn.initial_chi2, rc.initial_chi2, 1e-9 * rn.initial_chi2);
    EXPECT_NEAR(rn.final_chi2, rc.final_chi2, 1e-6 * rn.final_chi2);
    EXPECT_NEAR(rc.final_cost, rc.final_chi2, 1e-6 * rc.final_chi2);
    EXPECT_LT(max_pose_difference(native, ceres), 5e-5);
  }
}

TEST(Optimize, NativeEqualsCeresWithCorrelatedInformation) {
  // Non-diagonal information: matrixL() instead of matrixU() would give a different optimum.
  PoseGraph g = three_pose_line();
  Info3 info;
  info << 4.0, 1.5, 0.5, 1.5, 3.0, -0.7, 0.5, -0.7, 2.0;
  PoseGraph h;
  for (const PoseVertex& v : g.poses()) h.add_pose(v);
  for (PoseEdge e : g.pose_edges()) {
    e.information = info;
    e.measurement = Pose2(e.measurement.x(), 0.2, 0.3);
    h.add_edge(e);
  }
  PoseGraph native = h;
  PoseGraph ceres = h;
  const OptimizeResult rn = optimize(native, {.function_tolerance = 1e-12});
  const OptimizeResult rc = optimize(ceres, {.backend = Backend::kCeres, .function_tolerance = 1e-12});
  EXPECT_NEAR(rn.final_chi2, rc.final_chi2, 1e-8);
  EXPECT_LT(max_pose_difference(native, ceres), 1e-6);
}

TEST(Optimize, KeepsFixedVerticesAndReportsNoAutoGauge) {
  PoseGraph g = three_pose_line();
  g.set_fixed(VertexId{2});
  const Pose2 fixed = g.poses()[2].pose;
  const OptimizeResult r = optimize(g);
  ASSERT_TRUE(r.converged);
  EXPECT_FALSE(r.gauge.auto_fixed.has_value());
  EXPECT_POSE_NEAR(g.poses()[2].pose, fixed, 0.0);
  EXPECT_NEAR(r.final_chi2, 0.03, 1e-9);  // the same residuals: the gauge does not change chi2
}

TEST(Optimize, RefusesDisconnectedGraph) {
  PoseGraph g = three_pose_line();
  g.add_pose({VertexId{10}, Pose2(5, 5, 0)});
  g.add_pose({VertexId{11}, Pose2(6, 5, 0.2)});
  g.add_edge(PoseEdge{VertexId{10}, VertexId{11}, Pose2(1, 0, 0)});
  const PoseGraph before = g;
  const OptimizeResult r = optimize(g);
  EXPECT_EQ(r.status, OptimizeStatus::kDisconnected);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.gauge.components, 2u);
  EXPECT_NE(r.message.find("2 connected components"), std::string::npos) << r.message;
  EXPECT_EQ(max_pose_difference(g, before), 0.0);

  g.set_fixed(VertexId{10});  // now both components are anchored (0 auto-fixing is off)
  g.set_fixed(VertexId{0});
  const OptimizeResult anchored = optimize(g);
  EXPECT_TRUE(anchored.converged) << anchored.message;
  EXPECT_POSE_NEAR(g.pose(VertexId{11}).pose, Pose2(6, 5, 0), 1e-6);
}

TEST(Optimize, ReportsSingularProblem) {
  // Pose 2 sees only one point: its rotation about that point is free.
  PoseGraph g;
  g.add_pose({VertexId{0}, Pose2(0, 0, 0), true});
  g.add_point({VertexId{1}, Vec2(1.2, 0.1)});
  g.add_pose({VertexId{2}, Pose2(2, 0, 0)});
  g.add_edge(PosePointEdge{VertexId{0}, VertexId{1}, Vec2(1, 0)});
  g.add_edge(PosePointEdge{VertexId{2}, VertexId{1}, Vec2(-1, 0)});
  for (SolverType solver : {SolverType::kGaussNewton, SolverType::kDogLeg}) {
    PoseGraph h = g;
    const OptimizeResult r = optimize(h, {.solver = solver});
    EXPECT_EQ(r.status, OptimizeStatus::kSingular) << to_string(r.status);
  }
}

TEST(Optimize, AllFixedIsNothingToOptimize) {
  PoseGraph g = three_pose_line();
  for (VertexId id : {VertexId{0}, VertexId{1}, VertexId{2}}) g.set_fixed(id);
  const OptimizeResult r = optimize(g);
  EXPECT_EQ(r.status, OptimizeStatus::kNothingToOptimize);
  EXPECT_EQ(r.final_chi2, r.initial_chi2);
}

TEST(Optimize, SameInputSameOutput) {
  SyntheticGraph s = small_world(13);
  PoseGraph a = s.graph;
  PoseGraph b = s.graph;
  const OptimizeResult ra = optimize(a);
  const OptimizeResult rb = optimize(b);
  EXPECT_EQ(ra.final_chi2, rb.final_chi2);
  EXPECT_EQ(max_pose_difference(a, b), 0.0);
}

TEST(Optimize, LargeInitialErrorStillConverges) {
  // Dead reckoning with 0.05 rad yaw noise on 400 poses drifts far: LM and dog-leg must get
  // to the optimum GN finds from the truth.
  std::mt19937_64 rng(14);
  SyntheticGraph s = make_grid_world({.poses = 400, .sigma_yaw_rad = 0.05, .loop_probability = 1.0}, rng);
  PoseGraph from_truth = s.graph;
  for (std::size_t k = 0; k < s.truth.size(); ++k) from_truth.poses()[k].pose = s.truth[k];
  const OptimizeResult reference = optimize(from_truth, {.solver = SolverType::kGaussNewton});
  ASSERT_TRUE(reference.converged);
  for (SolverType solver : {SolverType::kLevenbergMarquardt, SolverType::kDogLeg}) {
    PoseGraph g = s.graph;
    const OptimizeResult r = optimize(g, {.solver = solver});
    EXPECT_TRUE(r.converged) << r.message;
    EXPECT_NEAR(r.final_chi2, reference.final_chi2, 1e-4 * reference.final_chi2);
  }
}

TEST(Optimize, RobustKernelsResistAFalseLoopClosure) {
  std::mt19937_64 rng(15);
  SyntheticGraph s = make_grid_world({.poses = 100, .loop_probability = 1.0}, rng);
  PoseGraph clean = s.graph;
  ASSERT_TRUE(optimize(clean).converged);
  PoseGraph corrupted = s.graph;
  corrupted.add_edge(PoseEdge{VertexId{5}, VertexId{80}, Pose2(0, 0, 0),
                              s.graph.pose_edges().front().information});
  PoseGraph plain = corrupted;
  optimize(plain);
  const double plain_error = testing::rms_translation_difference(plain, clean);
  for (RobustKernelType type :
       {RobustKernelType::kHuber, RobustKernelType::kCauchy, RobustKernelType::kDcs}) {
    PoseGraph g = corrupted;
    // DCS as in its paper: on loop closures only, phi above the inliers' chi2 (~3 here).
    const RobustKernel kernel = type == RobustKernelType::kDcs ? RobustKernel{type, 10.0, true}
                                                               : RobustKernel{type, 1.0};
    const OptimizeResult r = optimize(g, {.robust = kernel});
    EXPECT_TRUE(r.converged) << r.message;
    EXPECT_LT(r.final_cost, r.final_chi2);
    // Huber bounds the outlier's pull but does not remove it; Cauchy and DCS nearly do.
    const double bound = type == RobustKernelType::kHuber ? 0.8 : 0.2;
    EXPECT_LT(testing::rms_translation_difference(g, clean), bound * plain_error)
        << to_string(type);
  }
}

/// RMS translation error of a graph's poses against the ground truth.
double rms_error_to_truth(const PoseGraph& g, const std::vector<Pose2>& truth) {
  double sum = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    sum += (g.poses()[k].pose.translation() - truth[k].translation()).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(truth.size()));
}

// The hard case of docs/graph.md: a 900-pose grid world started from dead reckoning 8.3 m off,
// with 10 % random false loop closures. Every true loop closure starts with a chi2 of ~1e4,
// so a fixed kernel (DCS, phi 1) switches them off together with the false ones; GNC starts
// from least squares and tightens the kernel gradually.
TEST(Optimize, GncRecoversFromAPoorInitialGuessWithFalseLoops) {
  std::mt19937_64 rng(3);
  const SyntheticGraph s = make_grid_world({.poses = 900, .sigma_yaw_rad = 0.02}, rng);
  const double start_error = rms_error_to_truth(s.graph, s.truth);
  PoseGraph clean = s.graph;
  ASSERT_TRUE(optimize(clean).converged);
  const double clean_error = rms_error_to_truth(clean, s.truth);
  const PoseGraph corrupted = testing::with_false_loops(s.graph, 41);

  PoseGraph dcs = corrupted;
  optimize(dcs, {.robust = {RobustKernelType::kDcs, 1.0, /*odometry_exempt=*/true}});
  const double dcs_error = rms_error_to_truth(dcs, s.truth);

  for (const Backend backend : {Backend::kNative, Backend::kCeres}) {
    PoseGraph gnc = corrupted;
    const OptimizeResult r = optimize(
        gnc, {.backend = backend, .robust = {RobustKernelType::kGnc, 11.34, /*odometry_exempt=*/true}});
    EXPECT_TRUE(r.converged) << r.message;
    EXPECT_GT(r.gnc_stages, 5);
    EXPECT_FALSE(r.gnc_kept_dcs);  // the continuation's estimate, not the DCS one, wins here
    const double gnc_error = rms_error_to_truth(gnc, s.truth);
    EXPECT_LE(gnc_error, 1.05 * clean_error) << "backend " << static_cast<int>(backend);
    std::cout << "start " << start_error << " m, clean " << clean_error << " m, DCS " << dcs_error
              << " m, GNC " << gnc_error << " m (" << r.gnc_stages << " stages, " << r.iterations
              << " iterations)\n";
  }
  EXPECT_GT(start_error, 5.0);            // the initial guess is poor,
  EXPECT_GT(dcs_error, 2.0 * clean_error);  // and a fixed kernel fails from it
}

TEST(OptimizerConfig, ValidateNamesBadFields) {
  const OptimizerConfig bad{.max_iterations = 0, .initial_lambda = -1.0};
  try {
    bad.validate();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("max_iterations"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("initial_lambda"), std::string::npos);
  }
  EXPECT_NO_THROW(OptimizerConfig{}.validate());
  EXPECT_EQ(parse_solver("dogleg"), SolverType::kDogLeg);
  EXPECT_THROW(parse_backend("g2o"), std::invalid_argument);
}

}  // namespace
}  // namespace rfidslam::graph
