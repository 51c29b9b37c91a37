// Marginal covariances against a dense inverse of a numerically differentiated Hessian.
#include "rfidslam/graph/marginals.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "graph_test_util.hpp"
#include "rfidslam/graph/edge_errors.hpp"
#include "test_support.hpp"

namespace rfidslam::graph {
namespace {

// Brute force: H = J^T Omega J with J from central differences of every residual with respect
// to every free variable (poses 1.. and all points; pose 0 is the gauge).
Eigen::MatrixXd dense_covariance(PoseGraph g) {
  const int n_pose = static_cast<int>(g.poses().size()) - 1;
  const int dim = 3 * n_pose + 2 * static_cast<int>(g.points().size());
  auto perturb = [&](int var, double h) {
    if (var < 3 * n_pose) {
      PoseVertex& v = g.poses()[std::size_t(var / 3 + 1)];
      Vec3 x = v.pose.vector();
      x(var % 3) += h;
      v.pose = Pose2::from_vector(x);
    } else {
      const int q = var - 3 * n_pose;
      g.points()[std::size_t(q / 2)].position(q % 2) += h;
    }
  };
  auto residuals = [&]() {
    std::vector<double> r;
    for (const PoseEdge& e : g.pose_edges()) {
      const Vec3 v = Mat3(e.information.llt().matrixU()) *
                     pose_edge_error(g.pose(e.from).pose, g.pose(e.to).pose, e.measurement);
      r.insert(r.end(), v.data(), v.data() + 3);
    }
    for (const PosePointEdge& e : g.pose_point_edges()) {
      const Vec2 v = Mat2(e.information.llt().matrixU()) *
                     pose_point_edge_error(g.pose(e.pose).pose, g.point(e.point).position,
                                           e.measurement);
      r.insert(r.end(), v.data(), v.data() + 2);
    }
    return Eigen::Map<Eigen::VectorXd>(r.data(), Eigen::Index(r.size())).eval();
  };
  const Eigen::Index m = residuals().size();
  Eigen::MatrixXd J(m, dim);
  const double h = 1e-6;
  for (int var = 0; var < dim; ++var) {
    perturb(var, h);
    const Eigen::VectorXd plus = residuals();
    perturb(var, -2 * h);
    const Eigen::VectorXd minus = residuals();
    perturb(var, h);
    J.col(var) = (plus - minus) / (2 * h);
  }
  return (J.transpose() * J).inverse();
}

TEST(MarginalCovariances, EqualDenseInverse) {
  std::mt19937_64 rng(31);
  SyntheticGraph s = make_grid_world({.poses = 16, .loop_probability = 1.0}, rng);
  testing::add_landmarks(s, 3, rng);
  const PoseGraph& g = s.graph;
  const Eigen::MatrixXd full = dense_covariance(g);
  const int n_pose = static_cast<int>(g.poses().size()) - 1;
  std::vector<VertexId> ids = {VertexId{0}, VertexId{5}, VertexId{15}, g.points()[1].id};
  const std::vector<Marginal> m = marginal_covariances(g, ids);
  ASSERT_EQ(m.size(), ids.size());
  EXPECT_EQ(m[0].covariance, Eigen::MatrixXd::Zero(3, 3)) << "the gauge pose has no uncertainty";
  const double scale = full.cwiseAbs().maxCoeff();
  EXPECT_MATRIX_NEAR(m[1].covariance, full.block(3 * 4, 3 * 4, 3, 3), 1e-5 * scale);
  EXPECT_MATRIX_NEAR(m[2].covariance, full.block(3 * 14, 3 * 14, 3, 3), 1e-5 * scale);
  EXPECT_MATRIX_NEAR(m[3].covariance, full.block(3 * n_pose + 2, 3 * n_pose + 2, 2, 2), 1e-5 * scale);
  EXPECT_GT(m[2].covariance(0, 0), m[1].covariance(0, 0) * 0.5);
}

TEST(MarginalCovariances, RejectsUnknownVertex) {
  std::mt19937_64 rng(32);
  SyntheticGraph s = make_grid_world({.poses = 10}, rng);
  EXPECT_THROW(marginal_covariances(s.graph, {VertexId{99}}), std::invalid_argument);
}

}  // namespace
}  // namespace rfidslam::graph
