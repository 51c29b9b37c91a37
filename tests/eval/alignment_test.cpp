#include "rfidslam/eval/alignment.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

#include "test_support.hpp"

namespace rfidslam::eval {
namespace {

std::vector<Vec2> random_points(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  std::vector<Vec2> points;
  for (int i = 0; i < n; ++i) points.emplace_back(u(rng), u(rng));
  return points;
}

std::vector<Vec2> transformed(const Pose2& T, const std::vector<Vec2>& points) {
  std::vector<Vec2> out;
  for (const Vec2& p : points) out.push_back(T.act(p));
  return out;
}

TEST(AlignRigid, RecoversExactTransform) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < testing::kTrials; ++trial) {
    const Pose2 T = testing::random_pose(rng);
    const std::vector<Vec2> estimate = random_points(rng, 3 + trial % 20);
    EXPECT_POSE_NEAR(align_rigid(estimate, transformed(T, estimate)), T, 1e-9);
  }
}

// With noise the estimate stays close to the true transform, and no perturbation of it
// lowers the squared residual (it is the least-squares optimum).
TEST(AlignRigid, IsLeastSquaresOptimumUnderNoise) {
  std::mt19937_64 rng(12);
  std::normal_distribution<double> noise(0.0, 0.05);
  auto cost = [](const Pose2& T, const std::vector<Vec2>& e, const std::vector<Vec2>& t) {
    double sum = 0.0;
    for (std::size_t i = 0; i < e.size(); ++i) sum += (t[i] - T.act(e[i])).squaredNorm();
    return sum;
  };
  for (int trial = 0; trial < 50; ++trial) {
    const Pose2 T = testing::random_pose(rng);
    const std::vector<Vec2> estimate = random_points(rng, 50);
    std::vector<Vec2> truth = transformed(T, estimate);
    for (Vec2& p : truth) p += Vec2(noise(rng), noise(rng));
    const Pose2 fit = align_rigid(estimate, truth);
    EXPECT_POSE_NEAR(fit, T, 0.05);
    const double best = cost(fit, estimate, truth);
    for (int k = 0; k < 10; ++k) {
      const Pose2 nudged = fit * Pose2::exp(testing::random_tangent(rng, 1e-3));
      EXPECT_GE(cost(nudged, estimate, truth), best - 1e-9);
    }
  }
}

TEST(AlignRigid, OnePointGivesTranslationOnly) {
  const std::vector<Vec2> e{{1.0, 2.0}};
  const std::vector<Vec2> t{{4.0, -1.0}};
  EXPECT_POSE_NEAR(align_rigid(e, t), Pose2(3.0, -3.0, 0.0), 1e-12);
}

TEST(AlignRigid, RejectsEmptyAndMismatchedInput) {
  const std::vector<Vec2> none;
  const std::vector<Vec2> one{{0, 0}};
  const std::vector<Vec2> two{{0, 0}, {1, 1}};
  EXPECT_THROW(align_rigid(none, none), std::invalid_argument);
  EXPECT_THROW(align_rigid(one, two), std::invalid_argument);
}

}  // namespace
}  // namespace rfidslam::eval
