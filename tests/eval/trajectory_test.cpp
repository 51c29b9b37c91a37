#include "rfidslam/eval/trajectory.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "test_support.hpp"

namespace rfidslam::eval {
namespace {

Trajectory two_samples(const Pose2& a, const Pose2& b) { return {{0.0, a}, {2.0, b}}; }

TEST(Interpolate, ReturnsSamplesAtTheirTimes) {
  const Trajectory traj{{0.0, {0, 0, 0}}, {1.0, {1, 2, 0.5}}, {3.0, {4, 2, -1.0}}};
  for (const StampedPose& s : traj) EXPECT_POSE_NEAR(*interpolate(traj, s.t_s), s.pose, 1e-12);
}

TEST(Interpolate, MidpointIsLinearInPosition) {
  const Trajectory traj = two_samples({0, 0, 0}, {2, 4, 1.0});
  EXPECT_POSE_NEAR(*interpolate(traj, 1.0), Pose2(1, 2, 0.5), 1e-12);
  EXPECT_POSE_NEAR(*interpolate(traj, 0.5), Pose2(0.5, 1, 0.25), 1e-12);
}

TEST(Interpolate, YawTakesTheShortArcAcrossPi) {
  const Trajectory traj = two_samples({0, 0, kPi - 0.1}, {0, 0, -kPi + 0.1});
  EXPECT_NEAR(std::abs(interpolate(traj, 1.0)->yaw()), kPi, 1e-12);
  EXPECT_NEAR(interpolate(traj, 0.5)->yaw(), kPi - 0.05, 1e-12);
}

TEST(Interpolate, NulloptOutsideSpanAndAcrossGaps) {
  const Trajectory traj = two_samples({0, 0, 0}, {1, 0, 0});
  EXPECT_FALSE(interpolate(traj, -0.1));
  EXPECT_FALSE(interpolate(traj, 2.1));
  EXPECT_FALSE(interpolate(traj, 1.0, 1.5));
  EXPECT_TRUE(interpolate(traj, 1.0, 2.0));
  EXPECT_FALSE(interpolate(Trajectory{}, 0.0));
}

// Property: interpolated positions lie on the segment between the bracketing samples.
TEST(Interpolate, StaysOnSegment) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < testing::kTrials; ++trial) {
    const Pose2 a = testing::random_pose(rng);
    const Pose2 b = testing::random_pose(rng);
    const double s = unit(rng);
    const Pose2 p = *interpolate(two_samples(a, b), 2.0 * s);
    const Vec2 expected = a.translation() + s * (b.translation() - a.translation());
    EXPECT_NEAR((p.translation() - expected).norm(), 0.0, 1e-9);
    EXPECT_NEAR(std::abs(wrap_angle(p.yaw() - a.yaw())),
                s * std::abs(wrap_angle(b.yaw() - a.yaw())), 1e-9);
  }
}

TEST(Associate, PairsAndCountsSkipped) {
  const Trajectory truth{{0.0, {0, 0, 0}}, {10.0, {10, 0, 0}}};
  const Trajectory estimate{{-1.0, {0, 0, 0}}, {5.0, {5, 1, 0}}, {11.0, {0, 0, 0}}};
  const Association a = associate(estimate, truth);
  ASSERT_EQ(a.pairs.size(), 1u);
  EXPECT_EQ(a.skipped, 2u);
  EXPECT_POSE_NEAR(a.pairs[0].truth, Pose2(5, 0, 0), 1e-12);
  EXPECT_POSE_NEAR(a.pairs[0].estimate, Pose2(5, 1, 0), 1e-12);
}

TEST(Associate, RejectsUnsortedInput) {
  const Trajectory unsorted{{1.0, {}}, {0.0, {}}};
  EXPECT_THROW(associate(unsorted, unsorted), std::invalid_argument);
}

TEST(ToTrajectory, KeepsTimesAndPoses) {
  const std::vector<TruthState> truth{{0.5, {1, 2, 3}, false, false}};
  const Trajectory traj = to_trajectory(truth);
  ASSERT_EQ(traj.size(), 1u);
  EXPECT_EQ(traj[0].t_s, 0.5);
  EXPECT_POSE_NEAR(traj[0].pose, Pose2(1, 2, 3), 0.0);
}

}  // namespace
}  // namespace rfidslam::eval
