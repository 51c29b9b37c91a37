// Linear Lu & Milios: against a dense least-squares oracle, against the non-linear solvers,
// and its handling of gauge and disconnected graphs.
#include "rfidslam/graph/linear_solve.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include "graph_test_util.hpp"
#include "rfidslam/graph/edge_errors.hpp"
#include "test_support.hpp"

namespace rfidslam::graph {
namespace {

using testing::max_pose_difference;

// Dense oracle for an XY-XY graph with point 0 fixed: stack sqrt(Omega) (p_j - p_i - z) rows.
Eigen::VectorXd dense_least_squares(const PoseGraph& g) {
  const Eigen::Index n = static_cast<Eigen::Index>(g.points().size()) - 1;
  const Eigen::Index m = 2 * static_cast<Eigen::Index>(g.point_edges().size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, 2 * n);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(m);
  Eigen::Index row = 0;
  const Vec2 p0 = g.points()[0].position;
  for (const PointEdge& e : g.point_edges()) {
    const Mat2 U = e.information.llt().matrixU();
    const Eigen::Index i = static_cast<Eigen::Index>(g.find(e.from)->index) - 1;
    const Eigen::Index j = static_cast<Eigen::Index>(g.find(e.to)->index) - 1;
    Vec2 rhs = e.measurement;
    if (j >= 0) A.block(row, 2 * j, 2, 2) += U;
    if (i >= 0) A.block(row, 2 * i, 2, 2) -= U;
    if (i < 0) rhs += p0;
    if (j < 0) rhs -= p0;
    y.segment<2>(row) = U * rhs;
    row += 2;
  }
  return A.colPivHouseholderQr().solve(y);
}

TEST(SolveLinearPositions, TagGridEqualsDenseOracle) {
  std::mt19937_64 rng(21);
  SyntheticGraph s = make_tag_grid({.tags = 40, .loop_probability = 0.5}, rng);
  // Correlated, anisotropic information on some edges.
  PoseGraph g;
  for (const PointVertex& v : s.graph.points()) g.add_point(v);
  for (PointEdge e : s.graph.point_edges()) {
    if (e.from.value % 3 == 0) e.information << 500.0, 120.0, 120.0, 90.0;
    g.add_edge(e);
  }
  const Eigen::VectorXd oracle = dense_least_squares(g);
  const LinearSolveResult r = solve_linear_positions(g);
  ASSERT_TRUE(r.solved) << r.message;
  ASSERT_EQ(r.gauge.auto_fixed, VertexId{0});
  for (std::size_t k = 1; k < g.points().size(); ++k) {
    EXPECT_MATRIX_NEAR(g.points()[k].position, Vec2(oracle.segment<2>(2 * Eigen::Index(k - 1))), 1e-9);
  }
  EXPECT_NEAR(r.final_chi2, chi2(g), 1e-9);
  EXPECT_LT(r.final_chi2, r.initial_chi2);
}

TEST(SolveLinearPositions, EqualsNonLinearSolverOnTagGraph) {
  std::mt19937_64 rng(22);
  SyntheticGraph s = make_tag_grid({.tags = 500}, rng);
  PoseGraph linear = s.graph;
  PoseGraph nonlinear = s.graph;
  ASSERT_TRUE(solve_linear_positions(linear).solved);
  const OptimizeResult r = optimize(nonlinear, {.solver = SolverType::kGaussNewton});
  ASSERT_TRUE(r.converged);
  EXPECT_LT(max_pose_difference(linear, nonlinear), 1e-9);
  EXPECT_NEAR(chi2(linear), r.final_chi2, 1e-9 * r.final_chi2);
}

TEST(SolveLinearPositions, EqualsGaussNewtonWhenOrientationIsExact) {
  // Exact yaws in the estimate and the measurements, very confident yaw information: the
  // non-linear optimum keeps the yaws, so both solvers must find the same translations.
  std::mt19937_64 rng(23);
  SyntheticGraph s = make_grid_world({.poses = 300, .sigma_yaw_rad = 1e-9}, rng);
  PoseGraph g;
  for (std::size_t k = 0; k < s.graph.poses().size(); ++k) {
    PoseVertex v = s.graph.poses()[k];
    v.pose = Pose2(v.pose.translation(), s.truth[k].yaw());
    g.add_pose(v);
  }
  for (PoseEdge e : s.graph.pose_edges()) {
    const Pose2 truth = s.truth[std::size_t(e.from.value)].between(s.truth[std::size_t(e.to.value)]);
    e.measurement = Pose2(e.measurement.translation(), truth.yaw());
    e.information(2, 2) = 1e12;
    g.add_edge(e);
  }
  PoseGraph linear = g;
  PoseGraph nonlinear = g;
  const LinearSolveResult rl = solve_linear_positions(linear);
  ASSERT_TRUE(rl.solved);
  const OptimizeResult rn = optimize(nonlinear, {.solver = SolverType::kGaussNewton});
  ASSERT_TRUE(rn.converged);
  EXPECT_LT(max_pose_difference(linear, nonlinear), 1e-6);
  EXPECT_NEAR(rl.final_chi2, rn.final_chi2, 1e-6 * rn.final_chi2);
}

TEST(SolveLinearPositions, RefusesDisconnectedTagGraph) {
  PoseGraph g;
  for (std::int64_t k = 0; k < 4; ++k) g.add_point({VertexId{k}, Vec2(double(k), 0)});
  g.add_edge(PointEdge{VertexId{0}, VertexId{1}, Vec2(1, 0)});
  g.add_edge(PointEdge{VertexId{2}, VertexId{3}, Vec2(1, 0)});
  const LinearSolveResult r = solve_linear_positions(g);
  EXPECT_FALSE(r.solved);
  EXPECT_EQ(r.status, OptimizeStatus::kDisconnected);
  g.set_fixed(VertexId{2});
  g.set_fixed(VertexId{0});
  EXPECT_TRUE(solve_linear_positions(g).solved);
}

TEST(SolveLinearPositions, CholmodEqualsLdlt) {
  std::mt19937_64 rng(24);
  SyntheticGraph s = make_tag_grid({.tags = 300}, rng);
  PoseGraph a = s.graph;
  PoseGraph b = s.graph;
  ASSERT_TRUE(solve_linear_positions(a, LinearSolverType::kSimplicialLdlt).solved);
  ASSERT_TRUE(solve_linear_positions(b, LinearSolverType::kCholmodSupernodal).solved);
  EXPECT_LT(max_pose_difference(a, b), 1e-9);
}

}  // namespace
}  // namespace rfidslam::graph
