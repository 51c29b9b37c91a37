#include "rfidslam/core/pose2.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "test_support.hpp"

namespace rfidslam {
namespace {

using testing::kTrials;
using testing::numerical_jacobian;
using testing::random_pose;
using testing::random_tangent;

// Right-perturbation Jacobian of y(X) by finite differences: log(y(X)^-1 y(X exp(tau))).
Mat3 numerical_right_jacobian(const std::function<Pose2(const Pose2&)>& y, const Pose2& X) {
  const Pose2 y0 = y(X);
  return numerical_jacobian<3, 3>(
      [&](const Vec3& tau) { return y0.between(y(X * Pose2::exp(tau))).log(); }, Vec3::Zero());
}

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
  EXPECT_NEAR(wrap_angle(3.0 * kPi / 2.0), -kPi / 2.0, 1e-12);
  EXPECT_NEAR(wrap_angle(0.1 + 20.0 * kPi), 0.1, 1e-9);
}

RC_GTEST_PROP(WrapAngle, StaysInRangeAndKeepsDirection, ()) {
  const double a = *rc::gen::inRange(-100000000, 100000000) / 1000.0;
  const double w = wrap_angle(a);
  RC_ASSERT(w > -kPi);
  RC_ASSERT(w <= kPi);
  RC_ASSERT(std::abs(std::sin(w) - std::sin(a)) < 1e-6);
  RC_ASSERT(std::abs(std::cos(w) - std::cos(a)) < 1e-6);
}

TEST(Pose2, ComposeWithInverseIsIdentity) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Pose2 T = random_pose(rng);
    EXPECT_POSE_NEAR(T * T.inverse(), Pose2::identity(), 1e-9);
    EXPECT_POSE_NEAR(T.inverse() * T, Pose2::identity(), 1e-9);
  }
}

TEST(Pose2, ComposeIsAssociative) {
  std::mt19937_64 rng(8);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Pose2 A = random_pose(rng), B = random_pose(rng), C = random_pose(rng);
    EXPECT_POSE_NEAR((A * B) * C, A * (B * C), 1e-9);
  }
}

TEST(Pose2, BetweenRecoversRelativePose) {
  std::mt19937_64 rng(9);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Pose2 A = random_pose(rng), B = random_pose(rng);
    EXPECT_POSE_NEAR(A * A.between(B), B, 1e-9);
  }
}

TEST(Pose2, ActMatchesClosedForm) {
  const Pose2 T(1.0, 2.0, kPi / 2.0);
  const Vec2 p = T.act(Vec2(1.0, 0.0));
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.y(), 3.0, 1e-12);
}

TEST(Pose2, ExpLogRoundTrip) {
  std::mt19937_64 rng(10);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Pose2 T = random_pose(rng);
    EXPECT_POSE_NEAR(Pose2::exp(T.log()), T, 1e-9);
  }
  const Pose2 tiny(1e-3, -2e-3, 1e-10);
  EXPECT_POSE_NEAR(Pose2::exp(tiny.log()), tiny, 1e-12);
}

TEST(Pose2, ExpOfPureRotationAndTranslation) {
  EXPECT_POSE_NEAR(Pose2::exp(Vec3(0.0, 0.0, 0.5)), Pose2(0.0, 0.0, 0.5), 1e-12);
  EXPECT_POSE_NEAR(Pose2::exp(Vec3(1.0, 2.0, 0.0)), Pose2(1.0, 2.0, 0.0), 1e-12);
  // A quarter circle of arc length pi/2 and radius 1 ends at (1, 1) facing +y.
  EXPECT_POSE_NEAR(Pose2::exp(Vec3(kPi / 2.0, 0.0, kPi / 2.0)), Pose2(1.0, 1.0, kPi / 2.0),
                   1e-12);
}

TEST(Pose2, ComposeJacobiansMatchNumerical) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Pose2 A = random_pose(rng), B = random_pose(rng);
    Mat3 J_A, J_B;
    A.compose(B, &J_A, &J_B);
    EXPECT_MATRIX_NEAR(J_A, numerical_right_jacobian([&](const Pose2& X) { return X * B; }, A),
                       1e-6);
    EXPECT_MATRIX_NEAR(J_B, numerical_right_jacobian([&](const Pose2& X) { return A * X; }, B),
                       1e-6);
  }
}

TEST(Pose2, InverseJacobianMatchesNumerical) {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Pose2 A = random_pose(rng);
    Mat3 J;
    A.inverse(&J);
    EXPECT_MATRIX_NEAR(J, numerical_right_jacobian([](const Pose2& X) { return X.inverse(); }, A),
                       1e-6);
  }
}

TEST(Pose2, BetweenJacobiansMatchNumerical) {
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Pose2 A = random_pose(rng), B = random_pose(rng);
    Mat3 J_A, J_B;
    A.between(B, &J_A, &J_B);
    EXPECT_MATRIX_NEAR(
        J_A, numerical_right_jacobian([&](const Pose2& X) { return X.between(B); }, A), 1e-6);
    EXPECT_MATRIX_NEAR(
        J_B, numerical_right_jacobian([&](const Pose2& X) { return A.between(X); }, B), 1e-6);
  }
}

TEST(Pose2, ActJacobiansMatchNumerical) {
  std::mt19937_64 rng(14);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Pose2 A = random_pose(rng);
    const Vec2 p = random_tangent(rng, 5.0).head<2>();
    Eigen::Matrix<double, 2, 3> J_T;
    Mat2 J_p;
    A.act(p, &J_T, &J_p);
    const Eigen::Matrix<double, 2, 3> num_T = numerical_jacobian<2, 3>(
        [&](const Vec3& tau) { return (A * Pose2::exp(tau)).act(p); }, Vec3::Zero());
    const Mat2 num_p =
        numerical_jacobian<2, 2>([&](const Vec2& q) { return A.act(q); }, p);
    EXPECT_MATRIX_NEAR(J_T, num_T, 1e-6);
    EXPECT_MATRIX_NEAR(J_p, num_p, 1e-6);
  }
}

TEST(Pose2, ExpJacobianMatchesNumerical) {
  std::mt19937_64 rng(15);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Vec3 tau = trial % 10 == 0 ? Vec3(0.3, -0.2, 1e-9) : random_tangent(rng, 2.0);
    Mat3 J;
    const Pose2 E = Pose2::exp(tau, &J);
    const Mat3 num = numerical_jacobian<3, 3>(
        [&](const Vec3& d) { return E.between(Pose2::exp(tau + d)).log(); }, Vec3::Zero());
    EXPECT_MATRIX_NEAR(J, num, 1e-6);
  }
}

TEST(Pose2, LogJacobianMatchesNumerical) {
  std::mt19937_64 rng(16);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Pose2 A = random_pose(rng, 3.0);
    Mat3 J;
    const Vec3 tau = A.log(&J);
    if (std::abs(A.yaw()) > 3.0) continue;  // log is discontinuous at yaw = pi
    const Mat3 num = numerical_jacobian<3, 3>(
        [&](const Vec3& d) -> Vec3 { return (A * Pose2::exp(d)).log() - tau; }, Vec3::Zero());
    EXPECT_MATRIX_NEAR(J, num, 1e-5);
  }
}

TEST(Pose2, AdjointConjugatesExp) {
  std::mt19937_64 rng(17);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Pose2 A = random_pose(rng);
    const Vec3 tau = random_tangent(rng, 0.5);
    EXPECT_POSE_NEAR(A * Pose2::exp(tau) * A.inverse(), Pose2::exp(A.adjoint() * tau), 1e-9);
  }
}

}  // namespace
}  // namespace rfidslam
