// Edge residuals against their definition and their Jacobians against numerical derivatives.
#include "rfidslam/graph/edge_errors.hpp"

#include <gtest/gtest.h>

#include "rfidslam/graph/robust_kernel.hpp"
#include "test_support.hpp"

namespace rfidslam::graph {
namespace {

using testing::kTrials;
using testing::numerical_jacobian;
using testing::random_pose;
using testing::random_tangent;

Pose2 plus(const Pose2& X, const Vec3& d) { return Pose2::from_vector(X.vector() + d); }

// A measurement near the true relative pose, so that the yaw error stays away from +-pi where
// central differences would straddle the wrap.
Pose2 near_relative(const Pose2& X_i, const Pose2& X_j, std::mt19937_64& rng) {
  return X_i.between(X_j) * Pose2::exp(random_tangent(rng, 0.3));
}

TEST(PoseEdgeError, EqualsG2oDefinition) {
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Pose2 X_i = random_pose(rng);
    const Pose2 X_j = random_pose(rng);
    const Pose2 Z = random_pose(rng);
    const Pose2 E = Z.inverse() * (X_i.inverse() * X_j);  // t2v(Z^-1 (X_i^-1 X_j))
    const Vec3 e = pose_edge_error(X_i, X_j, Z);
    EXPECT_NEAR(e.x(), E.x(), 1e-9);
    EXPECT_NEAR(e.y(), E.y(), 1e-9);
    EXPECT_NEAR(wrap_angle(e.z() - E.yaw()), 0.0, 1e-12);
  }
}

TEST(PoseEdgeError, JacobiansMatchNumerical) {
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Pose2 X_i = random_pose(rng);
    const Pose2 X_j = random_pose(rng);
    const Pose2 Z = near_relative(X_i, X_j, rng);
    Mat3 J_i;
    Mat3 J_j;
    pose_edge_error(X_i, X_j, Z, &J_i, &J_j);
    const Mat3 N_i = numerical_jacobian<3, 3>(
        [&](const Vec3& d) { return pose_edge_error(plus(X_i, d), X_j, Z); }, Vec3::Zero());
    const Mat3 N_j = numerical_jacobian<3, 3>(
        [&](const Vec3& d) { return pose_edge_error(X_i, plus(X_j, d), Z); }, Vec3::Zero());
    EXPECT_MATRIX_NEAR(J_i, N_i, 1e-6);
    EXPECT_MATRIX_NEAR(J_j, N_j, 1e-6);
  }
}

TEST(PosePointEdgeError, EqualsPointInPoseFrameMinusMeasurement) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Pose2 X = random_pose(rng);
    const Vec2 p = random_tangent(rng, 5.0).head<2>();
    const Vec2 z = random_tangent(rng, 5.0).head<2>();
    EXPECT_MATRIX_NEAR(pose_point_edge_error(X, p, z), Vec2(X.inverse() * p - z), 1e-9);
  }
}

TEST(PosePointEdgeError, JacobiansMatchNumerical) {
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Pose2 X = random_pose(rng);
    const Vec2 p = random_tangent(rng, 5.0).head<2>();
    const Vec2 z = random_tangent(rng, 5.0).head<2>();
    Mat23 J_x;
    Mat2 J_p;
    pose_point_edge_error(X, p, z, &J_x, &J_p);
    const Mat23 N_x = numerical_jacobian<2, 3>(
        [&](const Vec3& d) { return pose_point_edge_error(plus(X, d), p, z); }, Vec3::Zero());
    const Mat2 N_p = numerical_jacobian<2, 2>(
        [&](const Vec2& d) { return pose_point_edge_error(X, p + d, z); }, Vec2::Zero());
    EXPECT_MATRIX_NEAR(J_x, N_x, 1e-6);
    EXPECT_MATRIX_NEAR(J_p, N_p, 1e-6);
  }
}

// The assembly (normal_equations.cpp) uses J_i = -I, J_j = I for XY-XY edges without calling
// a Jacobian function: check that convention numerically too.
TEST(PointEdgeError, JacobiansMatchNumerical) {
  const Vec2 p_i(1.5, -0.3);
  const Vec2 p_j(-2.0, 4.1);
  const Vec2 z(0.7, 0.2);
  const Mat2 N_i = numerical_jacobian<2, 2>(
      [&](const Vec2& d) { return point_edge_error(p_i + d, p_j, z); }, Vec2::Zero());
  const Mat2 N_j = numerical_jacobian<2, 2>(
      [&](const Vec2& d) { return point_edge_error(p_i, p_j + d, z); }, Vec2::Zero());
  EXPECT_MATRIX_NEAR(N_i, Mat2(-Mat2::Identity()), 1e-8);
  EXPECT_MATRIX_NEAR(N_j, Mat2(Mat2::Identity()), 1e-8);
}

TEST(Chi2, SumsWeightedSquaredErrorsWithoutHalf) {
  PoseGraph g;
  g.add_pose({VertexId{0}, Pose2(0, 0, 0)});
  g.add_pose({VertexId{1}, Pose2(1, 0, 0)});
  g.add_point({VertexId{2}, Vec2(1, 1)});
  g.add_point({VertexId{3}, Vec2(2, 1)});
  Info3 info = Vec3(2.0, 3.0, 4.0).asDiagonal();
  g.add_edge(PoseEdge{VertexId{0}, VertexId{1}, Pose2(1.5, 0.0, 0.1), info});  // e = (0.5,0,0.1)
  g.add_edge(PosePointEdge{VertexId{1}, VertexId{2}, Vec2(0, 2), 5.0 * Info2::Identity()});
  g.add_edge(PointEdge{VertexId{2}, VertexId{3}, Vec2(1, 0.5), Info2::Identity()});
  // pose edge: e = Z^-1 (1,0,0): translation R(-0.1) (-0.5, 0), yaw -0.1.
  const double pose_part = 2.0 * 0.25 * std::cos(0.1) * std::cos(0.1) +
                           3.0 * 0.25 * std::sin(0.1) * std::sin(0.1) + 4.0 * 0.01;
  EXPECT_NEAR(chi2(g), pose_part + 5.0 * 1.0 + 0.25, 1e-12);
}

TEST(RobustKernel, WeightIsDerivativeOfRho) {
  for (RobustKernelType type : {RobustKernelType::kHuber, RobustKernelType::kCauchy,
                                RobustKernelType::kDcs, RobustKernelType::kNone}) {
    const RobustKernel kernel{type, 1.7};
    for (double s : {0.01, 0.5, 2.0, 2.89, 5.0, 40.0, 1e4}) {
      const double h = 1e-6 * std::max(1.0, s);
      const double numeric =
          (evaluate_kernel(kernel, s + h).rho - evaluate_kernel(kernel, s - h).rho) / (2 * h);
      EXPECT_NEAR(evaluate_kernel(kernel, s).weight, numeric, 1e-6) << to_string(type) << " " << s;
    }
    EXPECT_NEAR(evaluate_kernel(kernel, 1e-4).rho, 1e-4, 1e-8) << "quadratic near zero";
  }
}

TEST(RobustKernel, DcsWeightMatchesAgarwalScaling) {
  const RobustKernel dcs{RobustKernelType::kDcs, 1.0};
  const double s = 9.0;  // scale = 2 phi / (phi + chi2) = 0.2
  EXPECT_NEAR(evaluate_kernel(dcs, s).weight, 0.04, 1e-15);
  EXPECT_EQ(evaluate_kernel(dcs, 0.5).weight, 1.0);
  EXPECT_THROW(parse_robust_kernel("tukey"), std::invalid_argument);
  EXPECT_EQ(parse_robust_kernel("cauchy"), RobustKernelType::kCauchy);
}

}  // namespace
}  // namespace rfidslam::graph
