// The 3x3 / 2x2 block Cholesky against Eigen's dense LDLT on the normal equations of a
// synthetic pose graph and a tag graph, and its refusal of a singular matrix.
#include "../../src/graph/block_cholesky.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "../../src/graph/normal_equations.hpp"
#include "rfidslam/graph/graph_check.hpp"
#include "rfidslam/graph/synthetic.hpp"

namespace rfidslam::graph::detail {
namespace {

template <int B>
void expect_solves_like_dense(const PoseGraph& g, bool translation_only) {
  NormalEquations ne(g, choose_gauge(g), translation_only, {}, LinearSolverType::kSimplicialLdlt);
  ne.linearize(g);
  const SparseMatrix& H = ne.hessian();
  ASSERT_TRUE(BlockCholesky<B>::fits(H));
  BlockCholesky<B> chol;
  chol.analyze(H);
  ASSERT_TRUE(chol.factorize(H, 1e-13));
  Eigen::VectorXd x = ne.b();
  chol.solve_in_place(x.data());
  const Eigen::MatrixXd dense = Eigen::MatrixXd(H).selfadjointView<Eigen::Upper>();
  const Eigen::VectorXd expected = dense.ldlt().solve(ne.b());
  EXPECT_LT((x - expected).norm(), 1e-9 * expected.norm());
  ASSERT_TRUE(chol.factorize(H, 1e-13));  // refactorising reuses the analysis
  Eigen::VectorXd again = ne.b();
  chol.solve_in_place(again.data());
  EXPECT_EQ(again, x);
}

TEST(BlockCholesky, PoseGraphEqualsDenseSolve) {
  std::mt19937_64 rng(3);
  const SyntheticGraph s = make_grid_world({.poses = 150, .loop_probability = 0.7}, rng);
  expect_solves_like_dense<3>(s.graph, false);
  expect_solves_like_dense<2>(s.graph, true);  // translation-only (linear Lu & Milios)
}

TEST(BlockCholesky, TagGraphEqualsDenseSolve) {
  std::mt19937_64 rng(4);
  expect_solves_like_dense<2>(make_tag_grid({.tags = 120}, rng).graph, false);
}

TEST(BlockCholesky, RejectsSingularAndMisalignedMatrices) {
  // Four 3x3 blocks; blocks 0 and 3 coupled in x by [[2, -2], [-2, 2]]: x0 + x3 is free.
  SparseMatrix H(12, 12);
  std::vector<Eigen::Triplet<double, int>> t;
  for (int c = 0; c < 12; ++c) {
    for (int r = (c / 3) * 3; r <= c; ++r) t.emplace_back(r, c, r == c ? (c % 3 == 0 ? 2.0 : 1.0) : 0.0);
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 9; c < 12; ++c) t.emplace_back(r, c, r == 0 && c == 9 ? -2.0 : 0.0);
  }
  H.setFromTriplets(t.begin(), t.end());
  H.makeCompressed();
  ASSERT_TRUE(BlockCholesky<3>::fits(H));
  BlockCholesky<3> chol;
  chol.analyze(H);
  EXPECT_FALSE(chol.factorize(H, 1e-13));
  EXPECT_FALSE(BlockCholesky<2>::fits(H));  // block (0, 3) rows 0-2 straddle 2x2 blocks
}

}  // namespace
}  // namespace rfidslam::graph::detail
