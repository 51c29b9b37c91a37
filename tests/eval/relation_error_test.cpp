#include "rfidslam/eval/relation_error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "test_support.hpp"

namespace rfidslam::eval {
namespace {

// Driving along a circle of radius 4 m at 1 m/s, sampled at 10 Hz for 20 s.
Trajectory circle_truth() {
  Trajectory truth;
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.1 * i;
    const double a = t / 4.0;
    truth.push_back({t, {4.0 * std::sin(a), 4.0 - 4.0 * std::cos(a), a}});
  }
  return truth;
}

TEST(Relations, FromTruthCoverTheSpan) {
  const std::vector<Relation> relations = relations_from_truth(circle_truth(), 1.0, 2.0);
  ASSERT_EQ(relations.size(), 10u);  // t1 = 0, 2, ..., 18
  EXPECT_NEAR(relations[0].T_1_2.yaw(), 0.25, 1e-12);
  EXPECT_NEAR(relations[0].T_1_2.translation().norm(), 8.0 * std::sin(0.125), 1e-12);
  EXPECT_THROW(relations_from_truth(circle_truth(), 0.0, 1.0), std::invalid_argument);
}

TEST(RelationError, ZeroForTruthInAnyFrame) {
  std::mt19937_64 rng(31);
  const Trajectory truth = circle_truth();
  const std::vector<Relation> relations = relations_from_truth(truth, 1.5, 0.5);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose2 T = testing::random_pose(rng);
    Trajectory estimate;
    for (const StampedPose& s : truth) estimate.push_back({s.t_s, T * s.pose});
    const RelationErrorResult r = relation_error(estimate, relations);
    EXPECT_EQ(r.used, relations.size());
    EXPECT_EQ(r.skipped, 0u);
    EXPECT_LT(r.translation_m.max, 1e-9);
    EXPECT_LT(r.rotation_deg.max, 1e-7);
  }
}

// A constant heading bias of b per metre travelled: every 1 s relation (1 m) is off by b in
// rotation, so the rotational error is b for all of them.
TEST(RelationError, MeasuresAHeadingDrift) {
  const Trajectory truth = circle_truth();
  const double bias = 0.02;
  Trajectory estimate;
  for (const StampedPose& s : truth) {
    // Integrate the truth's increments with the extra turn: a drifting dead-reckoning.
    if (estimate.empty()) {
      estimate.push_back(s);
      continue;
    }
    const Pose2 step = (&s - 1)->pose.between(s.pose) * Pose2(0, 0, bias * 0.1);
    estimate.push_back({s.t_s, estimate.back().pose * step});
  }
  const RelationErrorResult r = relation_error(estimate, relations_from_truth(truth, 1.0, 1.0));
  EXPECT_NEAR(r.rotation_deg.mean, rad_to_deg(bias), 1e-9);
  EXPECT_NEAR(r.rotation_deg.std, 0.0, 1e-9);
  EXPECT_GT(r.translation_m.mean, 0.0);
}

TEST(RelationError, CountsRelationsItCannotInterpolate) {
  const Trajectory truth = circle_truth();
  const Trajectory estimate(truth.begin(), truth.begin() + 101);                  // 0 .. 10 s
  const std::vector<Relation> relations = relations_from_truth(truth, 1.0, 1.0);  // 0..19
  const RelationErrorResult r = relation_error(estimate, relations);
  EXPECT_EQ(r.used, 10u);  // t1 = 0..9
  EXPECT_EQ(r.skipped, relations.size() - 10u);
}

}  // namespace
}  // namespace rfidslam::eval
