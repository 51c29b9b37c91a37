#include "rfidslam/tracking/pose_filter.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "test_support.hpp"

namespace rfidslam::tracking {
namespace {

using testing::numerical_jacobian;

TEST(MotionModel, JacobiansMatchNumericalDerivatives) {
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < testing::kTrials; ++trial) {
    const Vec3 l = testing::random_pose(rng).vector();
    const Vec2 u = testing::random_tangent(rng).head<2>();
    Mat3 J_l;
    Mat32 J_u;
    motion_model(l, u, &J_l, &J_u);
    const Mat3 N_l = numerical_jacobian<3, 3>([&](const Vec3& x) { return motion_model(x, u); }, l);
    const Mat32 N_u = numerical_jacobian<3, 2>([&](const Vec2& x) { return motion_model(l, x); }, u);
    EXPECT_MATRIX_NEAR(J_l, N_l, 1e-6);
    EXPECT_MATRIX_NEAR(J_u, N_u, 1e-6);
  }
}

TEST(ComposeAdditive, JacobiansMatchNumericalDerivatives) {
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < testing::kTrials; ++trial) {
    const Vec3 a = testing::random_pose(rng).vector();
    const Vec3 r = testing::random_tangent(rng, 2.0);
    Mat3 J_a;
    Mat3 J_r;
    const Vec3 out = compose_additive(a, r, &J_a, &J_r);
    EXPECT_POSE_NEAR(Pose2::from_vector(out), Pose2::from_vector(a) * Pose2::from_vector(r), 1e-12);
    EXPECT_MATRIX_NEAR(J_a, (numerical_jacobian<3, 3>([&](const Vec3& x) { return compose_additive(x, r); }, a)), 1e-6);
    EXPECT_MATRIX_NEAR(J_r, (numerical_jacobian<3, 3>([&](const Vec3& x) { return compose_additive(a, x); }, r)), 1e-6);
  }
}

// Straight line along x from an exact start, n steps of d with per-step variances (vd, va):
// var_x = n vd, var_yaw = n va, var_y = d^2 va sum_{m<n} m^2, cov(y, yaw) = d va sum_{m<n} m.
TEST(Predict, StraightLineCovarianceHasClosedForm) {
  const double d = 0.3, vd = 1e-4, va = 4e-4;
  PoseWithCovariance p;
  Cov2 Su = Cov2::Zero();
  Su(0, 0) = vd;
  Su(1, 1) = va;
  const int n = 25;
  for (int i = 0; i < n; ++i) p = predict(p, Vec2(d, 0.0), Su);
  const double s1 = (n - 1) * n / 2.0;
  const double s2 = (n - 1) * n * (2.0 * n - 1) / 6.0;
  EXPECT_NEAR(p.pose.x(), n * d, 1e-12);
  EXPECT_NEAR(p.cov(0, 0), n * vd, 1e-15);
  EXPECT_NEAR(p.cov(2, 2), n * va, 1e-15);
  EXPECT_NEAR(p.cov(1, 1), d * d * va * s2, 1e-12);
  EXPECT_NEAR(p.cov(1, 2), d * va * s1, 1e-12);
  EXPECT_NEAR(p.cov(0, 1), 0.0, 1e-15);
}

TEST(Predict, EquationOneEqualsCompositionWithForwardMotion) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < testing::kTrials; ++trial) {
    PoseWithCovariance prior{testing::random_pose(rng), Cov3::Identity() * 0.01};
    prior.cov(0, 2) = prior.cov(2, 0) = 0.003;
    const Vec2 u = testing::random_tangent(rng).head<2>();
    const Cov2 Su = Vec2(0.02, 0.001).asDiagonal();
    const PoseWithCovariance a = predict(prior, u, Su);
    const PoseWithCovariance b =
        predict(prior, Pose2(u.x(), 0.0, u.y()), Vec3(0.02, 0.0, 0.001).asDiagonal().toDenseMatrix());
    EXPECT_POSE_NEAR(a.pose, b.pose, 1e-12);
    EXPECT_MATRIX_NEAR(a.cov, b.cov, 1e-12);
  }
}

TEST(PoseFilter, RebasingDoesNotChangeTheEstimate) {
  std::mt19937_64 rng(4);
  PoseFilter rebased(PoseWithCovariance{Pose2(1.0, 2.0, 0.3), Cov3::Identity() * 1e-3});
  PoseWithCovariance direct{Pose2(1.0, 2.0, 0.3), Cov3::Identity() * 1e-3};
  const Cov2 Su = Vec2(1e-3, 2e-4).asDiagonal();
  for (int i = 0; i < 60; ++i) {
    const Vec2 u = testing::random_tangent(rng, 0.3).head<2>();
    rebased.predict(u, Su);
    direct = predict(direct, u, Su);
    if (i % 7 == 3) rebased.rebase();
  }
  EXPECT_POSE_NEAR(rebased.estimate().pose, direct.pose, 1e-9);
  EXPECT_MATRIX_NEAR(rebased.estimate().cov, direct.cov, 1e-12);
}

TEST(PoseFilter, CovarianceSinceTagRestartsAtZero) {
  PoseFilter f(PoseWithCovariance{Pose2(), Cov3::Identity()});
  const Cov2 Su = Vec2(1e-2, 1e-3).asDiagonal();
  f.predict(Vec2(1.0, 0.1), Su);
  f.reset_tag();
  EXPECT_MATRIX_NEAR(f.covariance_since_tag(), Cov3::Zero(), 0.0);
  EXPECT_GT(f.estimate().cov(0, 0), 1.0);  // global covariance keeps the start's
  f.predict(Vec2(0.5, 0.0), Su);
  const Cov3 since = f.covariance_since_tag();
  EXPECT_NEAR(since(2, 2), 1e-3, 1e-15);
  EXPECT_GT(since(0, 0), 0.0);
  EXPECT_LT(since(0, 0), f.estimate().cov(0, 0));
}

TEST(PoseFilter, FusingAnEqualEstimateHalvesTheCovariance) {
  PoseFilter f(PoseWithCovariance{Pose2(2.0, 0.0, kPi / 2), Cov3::Zero()});
  f.predict(Pose2(1.0, 0.0, 0.0), Vec3(0.04, 0.02, 0.01).asDiagonal().toDenseMatrix());  // to (2, 1)
  const Cov3 P = f.delta().cov;
  // Measurement in the world frame: same uncertainty as delta, rotated into the world.
  Mat3 R = Mat3::Identity();
  R.topLeftCorner<2, 2>() = Pose2(0, 0, kPi / 2).rotation();
  const PoseWithCovariance m{Pose2(2.1, 1.2, kPi / 2 + 0.02), R * P * R.transpose()};
  f.fuse_relative_to_anchor(m);
  EXPECT_MATRIX_NEAR(f.delta().cov, 0.5 * P, 1e-12);
  EXPECT_NEAR(f.estimate().pose.x(), 2.05, 1e-9);
  EXPECT_NEAR(f.estimate().pose.y(), 1.1, 1e-9);
  EXPECT_NEAR(f.estimate().pose.yaw(), kPi / 2 + 0.01, 1e-9);
}

// Monte Carlo: noise drawn from Sigma_u; the mean NEES of the final pose is ~3 (3 dof).
// A heading measurement on delta: the scalar Kalman update in closed form, and the position
// moves through its correlation with the heading.
TEST(PoseFilter, AbsoluteYawUpdateHasClosedForm) {
  PoseFilter f(PoseWithCovariance{Pose2(1.0, 2.0, 0.5), Cov3::Zero()});
  f.predict(Vec2(0.0, 0.1), Cov2(Vec2(0.01, 0.04).asDiagonal()));  // turn, then drive:
  f.predict(Vec2(2.0, 0.0), Cov2(Vec2(0.01, 1e-6).asDiagonal()));  // position-yaw correlation
  const PoseWithCovariance before = f.delta();
  const double c = before.cov(2, 2);
  const double r = 0.02;
  const double z = 0.5 + before.pose.yaw() + 0.1;  // world yaw 0.1 rad above the estimate
  f.fuse_yaw_relative_to_anchor(z, r);
  const PoseWithCovariance after = f.delta();
  EXPECT_NEAR(after.pose.yaw() - before.pose.yaw(), c / (c + r) * 0.1, 1e-12);
  EXPECT_NEAR(after.cov(2, 2), c * r / (c + r), 1e-12);
  ASSERT_GT(before.cov(1, 2), 0.05);  // the test needs the correlation
  EXPECT_NEAR(after.pose.x() - before.pose.x(), before.cov(0, 2) / (c + r) * 0.1, 1e-12);
  EXPECT_NEAR(after.pose.y() - before.pose.y(), before.cov(1, 2) / (c + r) * 0.1, 1e-12);
  EXPECT_NEAR(after.cov(1, 1), before.cov(1, 1) - before.cov(1, 2) * before.cov(1, 2) / (c + r), 1e-12);
}

TEST(PoseFilter, PredictionIsConsistent) {
  std::mt19937_64 rng(6);
  const Cov2 Su = Vec2(4e-4, 1e-4).asDiagonal();
  std::normal_distribution<double> nd(0.0, std::sqrt(Su(0, 0)));
  std::normal_distribution<double> na(0.0, std::sqrt(Su(1, 1)));
  const int trials = 1000;
  double sum = 0.0;
  for (int t = 0; t < trials; ++t) {
    PoseFilter f;
    Pose2 truth;
    for (int i = 0; i < 40; ++i) {
      const Vec2 u(0.1, 0.02);
      truth = truth * Pose2(u.x() + nd(rng), 0.0, u.y() + na(rng));
      f.predict(u, Su);
    }
    const PoseWithCovariance e = f.estimate();
    Vec3 err = e.pose.vector() - truth.vector();
    err.z() = wrap_angle(err.z());
    sum += err.dot(e.cov.ldlt().solve(err));
  }
  // 95 % interval of the mean of 1000 chi^2(3) values: 3 +- 1.96 sqrt(6 / 1000).
  EXPECT_NEAR(sum / trials, 3.0, 0.16);
}

}  // namespace
}  // namespace rfidslam::tracking
