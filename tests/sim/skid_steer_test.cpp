// Skid-steer kinematics against closed forms, and wheel-tick dead reckoning.
#include "rfidslam/sim/skid_steer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_support.hpp"

namespace rfidslam::sim {
namespace {

using testing::kTrials;

TEST(SkidSteer, WheelSpeedsRoundTrip) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < kTrials; ++trial) {
    const BodyVelocity in{u(rng), u(rng)};
    const BodyVelocity out = body_velocity(wheel_speeds(in, 0.4), 0.4);
    EXPECT_NEAR(out.v_m_s, in.v_m_s, 1e-12);
    EXPECT_NEAR(out.w_rad_s, in.w_rad_s, 1e-12);
  }
}

TEST(SkidSteer, ArcMatchesCircleClosedForm) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Pose2 start = testing::random_pose(rng);
    const BodyVelocity vel{u(rng), 2.0 * u(rng)};
    const double t = 3.0 * std::abs(u(rng)) + 0.1;
    const Pose2 end = integrate_arc(start, vel, t);
    // Closed form: circle of radius v / w around the centre left of the start.
    const double radius = vel.v_m_s / vel.w_rad_s;
    const Vec2 centre =
        start.translation() + radius * Vec2(-std::sin(start.yaw()), std::cos(start.yaw()));
    const double yaw = start.yaw() + vel.w_rad_s * t;
    const Vec2 expected = centre + radius * Vec2(std::sin(yaw), -std::cos(yaw));
    EXPECT_POSE_NEAR(end, Pose2(expected, yaw), 1e-9);
  }
}

TEST(SkidSteer, ArcIsComposableInSmallSteps) {
  const Pose2 start(1.0, 2.0, 0.3);
  const BodyVelocity vel{0.4, -0.7};
  Pose2 stepped = start;
  for (int i = 0; i < 1000; ++i) stepped = integrate_arc(stepped, vel, 0.005);
  EXPECT_POSE_NEAR(stepped, integrate_arc(start, vel, 5.0), 1e-9);
}

TEST(SkidSteer, StraightLineWithoutTurn) {
  const Pose2 end = integrate_arc(Pose2(0, 0, kPi / 2), {0.5, 0.0}, 4.0);
  EXPECT_POSE_NEAR(end, Pose2(0.0, 2.0, kPi / 2), 1e-12);
}

TEST(WheelOdometry, ReproducesTheMotionThatMadeTheTicks) {
  // Ticks made from a known arc are integrated back to the same arc (up to tick resolution).
  const double tpm = 1e6;
  const double track = 0.4;
  const BodyVelocity vel{0.3, 0.5};
  std::vector<WheelTicks> ticks;
  std::array<double, 4> travel{};
  for (int k = 0; k <= 500; ++k) {
    WheelTicks t;
    t.t_s = 0.02 * k;
    for (std::size_t i = 0; i < 4; ++i) t.ticks[i] = std::llround(travel[i] * tpm);
    ticks.push_back(t);
    const WheelSpeeds w = wheel_speeds(vel, track);
    for (std::size_t i = 0; i < 4; ++i) travel[i] += w[i] * 0.02;
  }
  const std::vector<StampedPose> poses = integrate_wheel_ticks(ticks, tpm, track);
  EXPECT_POSE_NEAR(poses.back().pose, integrate_arc(Pose2(), vel, 10.0), 1e-4);
  WheelOdometry odometry(tpm, track);
  for (const WheelTicks& t : ticks) odometry.update(t);
  EXPECT_NEAR(odometry.distance_m(), 3.0, 1e-4);
  EXPECT_NEAR(odometry.turn_rad(), 5.0, 1e-4);
}

TEST(WheelOdometry, RejectsBadGeometry) {
  EXPECT_THROW(WheelOdometry(0.0, 0.4), std::invalid_argument);
  EXPECT_THROW(WheelOdometry(100.0, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace rfidslam::sim
