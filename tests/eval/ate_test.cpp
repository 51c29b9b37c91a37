#include "rfidslam/eval/ate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_support.hpp"

namespace rfidslam::eval {
namespace {

// A figure-eight-like drive sampled at 10 Hz.
Trajectory wiggly_truth(int samples = 200) {
  Trajectory truth;
  for (int i = 0; i < samples; ++i) {
    const double t = 0.1 * i;
    const double x = 5.0 * std::sin(0.2 * t);
    const double y = 3.0 * std::sin(0.4 * t);
    const double yaw = std::atan2(1.2 * std::cos(0.4 * t), 1.0 * std::cos(0.2 * t));
    truth.push_back({t, {x, y, yaw}});
  }
  return truth;
}

Trajectory moved(const Pose2& T, const Trajectory& traj) {
  Trajectory out;
  for (const StampedPose& s : traj) out.push_back({s.t_s, T * s.pose});
  return out;
}

TEST(Ate, ZeroForTheTruthInAnotherFrame) {
  std::mt19937_64 rng(21);
  const Trajectory truth = wiggly_truth();
  for (int trial = 0; trial < 20; ++trial) {
    const Pose2 T = testing::random_pose(rng);
    const AteResult r = absolute_trajectory_error(moved(T, truth), truth);
    EXPECT_LT(r.position_m.max, 1e-9);
    EXPECT_LT(r.heading_deg.max, 1e-7);
    EXPECT_POSE_NEAR(r.T_truth_estimate, T.inverse(), 1e-9);
    EXPECT_EQ(r.position_m.count, truth.size());
  }
}

TEST(Ate, WithoutAlignmentMeasuresTheOffset) {
  const Trajectory truth = wiggly_truth();
  const AteResult r = absolute_trajectory_error(moved(Pose2(0.3, 0.4, 0.0), truth), truth,
                                                {.alignment = AlignmentMode::kNone});
  EXPECT_NEAR(r.position_m.mean, 0.5, 1e-9);
  EXPECT_NEAR(r.position_m.std, 0.0, 1e-9);
  EXPECT_NEAR(r.heading_deg.max, 0.0, 1e-9);
}

// Property: ATE is invariant to a rigid motion of the estimate, and with small isotropic noise
// of sigma per axis the RMSE is close to sigma * sqrt(2).
TEST(Ate, InvariantToRigidMotionAndMatchesNoiseLevel) {
  std::mt19937_64 rng(22);
  const double sigma = 0.05;
  std::normal_distribution<double> noise(0.0, sigma);
  const Trajectory truth = wiggly_truth(2000);
  Trajectory noisy;
  for (const StampedPose& s : truth) {
    noisy.push_back({s.t_s, {s.pose.x() + noise(rng), s.pose.y() + noise(rng), s.pose.yaw()}});
  }
  const AteResult base = absolute_trajectory_error(noisy, truth);
  EXPECT_NEAR(base.position_m.rmse, sigma * std::sqrt(2.0), 0.1 * sigma);
  for (int trial = 0; trial < 10; ++trial) {
    const AteResult r = absolute_trajectory_error(moved(testing::random_pose(rng), noisy), truth);
    EXPECT_NEAR(r.position_m.mean, base.position_m.mean, 1e-9);
    EXPECT_NEAR(r.heading_deg.mean, base.heading_deg.mean, 1e-6);
  }
}

TEST(Ate, AssociatesByTimeAndCountsSkipped) {
  const Trajectory truth = wiggly_truth();  // 0 .. 19.9 s
  Trajectory estimate;
  for (double t = 0.05; t < 25.0; t += 1.0)
    estimate.push_back({t, *interpolate(truth, std::min(t, 19.9))});
  const AteResult r = absolute_trajectory_error(estimate, truth);
  EXPECT_EQ(r.skipped, 5u);  // 20.05 .. 24.05
  EXPECT_EQ(r.position_errors_m.size(), 20u);
  EXPECT_LT(r.position_m.max, 1e-9);
}

TEST(PointSetError, AlignsTagMaps) {
  std::mt19937_64 rng(23);
  const Pose2 T = testing::random_pose(rng);
  const std::vector<Vec2> truth{{0, 0}, {4, 0}, {4, 3}, {0, 3}};
  std::vector<Vec2> estimate;
  for (const Vec2& p : truth) estimate.push_back(T.act(p));
  const PointSetErrorResult r = point_set_error(estimate, truth);
  EXPECT_LT(r.position_m.max, 1e-9);
  const PointSetErrorResult raw = point_set_error(truth, truth, AlignmentMode::kNone);
  EXPECT_EQ(raw.position_m.max, 0.0);
}

}  // namespace
}  // namespace rfidslam::eval
