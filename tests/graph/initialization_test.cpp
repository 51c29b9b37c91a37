// initialize_orientation_first against a ring whose odometry drifted by many radians.
#include "rfidslam/graph/initialization.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "rfidslam/core/angle.hpp"
#include "rfidslam/graph/optimizer.hpp"

namespace rfidslam::graph {
namespace {

/// A robot circling a 40-pose ring five times; its odometry turns 0.05 rad too far per step
/// (10 rad over the run); a loop edge ties each pose to the one a lap earlier (same place).
PoseGraph drifted_ring(std::vector<Pose2>& truth) {
  constexpr int kRing = 40;
  constexpr int kLaps = 5;
  constexpr double kRadius = 5.0;
  const double step = 2.0 * kPi / kRing;
  truth.clear();
  for (int k = 0; k < kRing * kLaps; ++k) {
    const double a = step * k;
    truth.emplace_back(kRadius * std::cos(a), kRadius * std::sin(a), a + kPi / 2);
  }
  PoseGraph g;
  std::vector<Pose2> biased;
  Pose2 odo = truth[0];
  for (std::size_t k = 0; k < truth.size(); ++k) {
    g.add_pose({.id = VertexId{std::int64_t(k)}, .pose = odo, .fixed = k == 0});
    if (k + 1 == truth.size()) break;
    const Pose2 delta = truth[k].between(truth[k + 1]);
    biased.emplace_back(delta.translation(), delta.yaw() + 0.05);
    odo = odo * biased.back();
  }
  for (std::size_t k = 0; k < biased.size(); ++k) {
    g.add_edge({.from = VertexId{std::int64_t(k)}, .to = VertexId{std::int64_t(k + 1)},
                .measurement = biased[k], .information = Vec3(100.0, 100.0, 400.0).asDiagonal()});
  }
  for (std::size_t k = kRing; k < truth.size(); ++k) {
    g.add_edge({.from = VertexId{std::int64_t(k - kRing)}, .to = VertexId{std::int64_t(k)},
                .measurement = Pose2::identity(),
                .information = Vec3(1e4, 1e4, 1e4).asDiagonal()});
  }
  return g;
}

double max_position_error(const PoseGraph& g, const std::vector<Pose2>& truth) {
  double worst = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    worst = std::max(worst, (g.poses()[k].pose.translation() - truth[k].translation()).norm());
  }
  return worst;
}

TEST(OrientationFirst, RecoversARingWhoseOdometryDriftedByTenRadians) {
  std::vector<Pose2> truth;
  PoseGraph from_odometry = drifted_ring(truth);
  PoseGraph initialised = from_odometry;
  ASSERT_GT(max_position_error(from_odometry, truth), 5.0);
  initialize_orientation_first(initialised);
  EXPECT_LT(max_position_error(initialised, truth), 0.5);  // before any iteration
  optimize(initialised);
  EXPECT_LT(max_position_error(initialised, truth), 0.5);
  EXPECT_NEAR(initialised.poses()[120].pose.yaw(), truth[120].yaw(), 0.1);
}

TEST(OrientationFirst, LeavesAGraphWithoutEdgesAsItIs) {
  PoseGraph g;
  g.add_pose({.id = VertexId{0}, .pose = Pose2(1.0, 2.0, 0.3), .fixed = true});
  g.add_pose({.id = VertexId{1}, .pose = Pose2(4.0, 5.0, 0.6)});
  initialize_orientation_first(g);
  EXPECT_DOUBLE_EQ(g.poses()[1].pose.x(), 4.0);
  EXPECT_DOUBLE_EQ(g.poses()[1].pose.yaw(), 0.6);
}

}  // namespace
}  // namespace rfidslam::graph
