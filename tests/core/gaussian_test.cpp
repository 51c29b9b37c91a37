#include "rfidslam/core/gaussian.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "rfidslam/core/random.hpp"
#include "test_support.hpp"

namespace rfidslam {
namespace {

Cov3 random_covariance(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Mat3 A;
  for (int i = 0; i < 9; ++i) A(i) = u(rng);
  return A * A.transpose() + 0.01 * Mat3::Identity();
}

// Kleiner Eq. 3-4 verbatim, with explicit inverses: the closed form to compare against.
Gaussian3 fuse_closed_form(const Gaussian3& a, const Gaussian3& b) {
  const Mat3 S = (a.cov.inverse() + b.cov.inverse()).inverse();
  return {S * (a.cov.inverse() * a.mean + b.cov.inverse() * b.mean), S};
}

TEST(Fuse, MatchesClosedFormOfKleinerEquations3And4) {
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < testing::kTrials; ++trial) {
    const Gaussian3 a{testing::random_tangent(rng, 5.0), random_covariance(rng)};
    const Gaussian3 b{testing::random_tangent(rng, 5.0), random_covariance(rng)};
    const Gaussian3 got = fuse(a, b);
    const Gaussian3 want = fuse_closed_form(a, b);
    EXPECT_MATRIX_NEAR(got.mean, want.mean, 1e-7);
    EXPECT_MATRIX_NEAR(got.cov, want.cov, 1e-9);
  }
}

TEST(Fuse, EqualCovariancesAverageTheMeans) {
  const Gaussian2 a{Vec2(0.0, 0.0), Mat2::Identity()};
  const Gaussian2 b{Vec2(2.0, 4.0), Mat2::Identity()};
  const Gaussian2 f = fuse(a, b);
  EXPECT_MATRIX_NEAR(f.mean, Vec2(1.0, 2.0), 1e-12);
  EXPECT_MATRIX_NEAR(f.cov, 0.5 * Mat2::Identity(), 1e-12);
}

TEST(Fuse, ExactEstimateWins) {
  const Gaussian2 a{Vec2(1.0, 1.0), Mat2::Zero()};
  const Gaussian2 b{Vec2(5.0, 5.0), Mat2::Identity()};
  EXPECT_MATRIX_NEAR(fuse(a, b).mean, Vec2(1.0, 1.0), 1e-12);
}

TEST(Fuse, RejectsSingularSum) {
  const Gaussian2 a{Vec2::Zero(), Mat2::Zero()};
  EXPECT_THROW(fuse(a, a), std::invalid_argument);
}

TEST(Fuse, PoseYawIsFusedAcrossTheWrap) {
  const PoseWithCovariance a{Pose2(0.0, 0.0, kPi - 0.1), Cov3::Identity()};
  const PoseWithCovariance b{Pose2(0.0, 0.0, -kPi + 0.1), Cov3::Identity()};
  EXPECT_NEAR(std::abs(fuse(a, b).pose.yaw()), kPi, 1e-9);
}

TEST(Gaussian, SampleHasTheRequestedMoments) {
  Rng rng(3);
  const Gaussian2 g{Vec2(1.0, -2.0), (Mat2() << 2.0, 0.6, 0.6, 0.5).finished()};
  const int n = 200000;
  Vec2 mean = Vec2::Zero();
  Mat2 second = Mat2::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec2 s = sample(g, rng);
    mean += s;
    second += (s - g.mean) * (s - g.mean).transpose();
  }
  EXPECT_MATRIX_NEAR(mean / n, g.mean, 0.02);
  EXPECT_MATRIX_NEAR(second / n, g.cov, 0.03);
}

TEST(Gaussian, MahalanobisOfOneSigmaIsOne) {
  const Gaussian2 g{Vec2::Zero(), (Mat2() << 4.0, 0.0, 0.0, 1.0).finished()};
  EXPECT_NEAR(mahalanobis_squared(g, Vec2(2.0, 0.0)), 1.0, 1e-12);
}

TEST(Gaussian, EllipseAxes) {
  const Ellipse e = covariance_ellipse((Mat2() << 1.0, 0.0, 0.0, 9.0).finished());
  EXPECT_NEAR(e.major_sigma, 3.0, 1e-12);
  EXPECT_NEAR(e.minor_sigma, 1.0, 1e-12);
  EXPECT_NEAR(std::abs(std::sin(e.angle_rad)), 1.0, 1e-12);
}

TEST(Random, SameSeedSameStreamDifferentNamesDiffer) {
  Rng a = make_rng(42, "laser");
  Rng b = make_rng(42, "laser");
  Rng c = make_rng(42, "uhf");
  EXPECT_EQ(a(), b());
  EXPECT_NE(a(), c());
  EXPECT_NE(derive_seed(1, std::uint64_t{0}), derive_seed(1, std::uint64_t{1}));
  EXPECT_NE(derive_seed(1, std::uint64_t{0}), derive_seed(2, std::uint64_t{0}));
}

}  // namespace
}  // namespace rfidslam
