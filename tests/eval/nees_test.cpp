#include "rfidslam/eval/nees.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

#include "test_support.hpp"

namespace rfidslam::eval {
namespace {

// Reference quantiles from standard chi-square tables.
TEST(ChiSquare, QuantilesMatchTables) {
  EXPECT_NEAR(chi_square_quantile(0.95, 2), 5.991, 1e-3);
  EXPECT_NEAR(chi_square_quantile(0.99, 2), 9.210, 1e-3);
  EXPECT_NEAR(chi_square_quantile(0.025, 3), 0.2158, 1e-4);
  EXPECT_NEAR(chi_square_quantile(0.975, 3), 9.348, 1e-3);
  EXPECT_NEAR(chi_square_quantile(0.95, 100), 124.342, 1e-3);
  EXPECT_NEAR(chi_square_quantile(0.05, 1), 0.00393, 1e-5);
}

TEST(ChiSquare, CdfInvertsQuantile) {
  for (double dof : {1.0, 2.0, 3.0, 7.5, 30.0, 600.0}) {
    for (double p : {0.001, 0.05, 0.5, 0.95, 0.999}) {
      EXPECT_NEAR(chi_square_cdf(chi_square_quantile(p, dof), dof), p, 1e-10);
    }
  }
  // Two degrees of freedom have the closed form 1 - exp(-x / 2).
  for (double x : {0.1, 1.0, 4.0, 20.0}) {
    EXPECT_NEAR(chi_square_cdf(x, 2.0), 1.0 - std::exp(-0.5 * x), 1e-13);
  }
}

TEST(Nees, PoseWrapsYawAndUsesCovariance) {
  const PoseWithCovariance estimate{{1.0, 0.0, kPi - 0.05},
                                    Cov3(Vec3(0.25, 1.0, 0.01).asDiagonal())};
  const Pose2 truth(0.0, 0.0, -kPi + 0.05);
  EXPECT_NEAR(nees(estimate, truth), 1.0 / 0.25 + 0.1 * 0.1 / 0.01, 1e-9);
  EXPECT_THROW(nees(PoseWithCovariance{{}, Cov3::Zero()}, truth), std::invalid_argument);
}

// Property: samples drawn from the claimed covariance are consistent (the mean NEES falls
// inside the 95% bounds in about 95% of the trials), and samples from a covariance four times
// larger than claimed never are.
TEST(Nees, ConsistentSamplesStayWithinBounds) {
  std::mt19937_64 rng(41);
  Cov3 P;
  P << 0.04, 0.01, 0.0, 0.01, 0.09, 0.002, 0.0, 0.002, 0.01;
  const Pose2 truth(1.0, 2.0, 3.0);
  const int trials = 200;
  int consistent = 0;
  for (int trial = 0; trial < trials; ++trial) {
    std::vector<double> good;
    std::vector<double> overconfident;
    for (int i = 0; i < 100; ++i) {
      const Vec3 e = sample(Gaussian3{Vec3::Zero(), P}, rng);
      const Pose2 estimate = Pose2::from_vector(truth.vector() + e);
      good.push_back(nees(PoseWithCovariance{estimate, P}, truth));
      overconfident.push_back(nees(PoseWithCovariance{estimate, 0.25 * P}, truth));
    }
    consistent += summarize_nees(good, 3, 0.95).consistent ? 1 : 0;
    const NeesSummary bad = summarize_nees(overconfident, 3, 0.95);
    EXPECT_FALSE(bad.consistent);
    EXPECT_GT(bad.mean, bad.bounds.upper);
  }
  // Binomial(200, 0.95): mean 190, standard deviation 3.1.
  EXPECT_GE(consistent, 180);
  EXPECT_LE(consistent, 199);
}

TEST(Nees, PositionNees) {
  const Gaussian2 estimate{Vec2(1.0, 1.0), Cov2(Vec2(1.0, 4.0).asDiagonal())};
  EXPECT_NEAR(nees(estimate, Vec2(0.0, 0.0)), 1.25, 1e-12);
}

TEST(MeanNeesBounds, NarrowWithMoreSamplesAroundDof) {
  const NeesBounds one = mean_nees_bounds(2, 1, 0.95);
  EXPECT_NEAR(one.lower, chi_square_quantile(0.025, 2), 1e-9);
  EXPECT_NEAR(one.upper, chi_square_quantile(0.975, 2), 1e-9);
  const NeesBounds many = mean_nees_bounds(2, 1000, 0.95);
  EXPECT_LT(many.lower, 2.0);
  EXPECT_GT(many.upper, 2.0);
  EXPECT_LT(many.upper - many.lower, 0.4);
  EXPECT_THROW(mean_nees_bounds(0, 10), std::invalid_argument);
  EXPECT_THROW(summarize_nees(std::vector<double>{}, 2), std::invalid_argument);
}

}  // namespace
}  // namespace rfidslam::eval
