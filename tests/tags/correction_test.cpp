#include "rfidslam/tags/correction.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace rfidslam::tags {
namespace {

std::vector<StampedPose> straight_line(int n) {
  std::vector<StampedPose> out;
  for (int i = 0; i <= n; ++i) out.push_back({double(i), Pose2(double(i), 0.0, 0.0)});
  return out;
}

TEST(Correction, NoCorrectionsLeaveTheTrajectory) {
  const auto tracked = straight_line(5);
  const auto out = correct_trajectory(tracked, {});
  ASSERT_EQ(out.size(), tracked.size());
  for (std::size_t i = 0; i < out.size(); ++i) EXPECT_POSE_NEAR(out[i].pose, tracked[i].pose, 0);
}

TEST(Correction, TranslationsBlendInProportionToTravelledDistance) {
  const auto tracked = straight_line(10);
  const std::vector<PoseCorrection> c{{0.0, tracked[0].pose, Pose2(0.0, 0.0, 0.0)},
                                      {10.0, tracked[10].pose, Pose2(10.0, 1.0, 0.0)}};
  const auto out = correct_trajectory(tracked, c);
  for (int i = 0; i <= 10; ++i) {
    EXPECT_POSE_NEAR(out[i].pose, Pose2(i, 0.1 * i, 0.0), 1e-9) << i;
  }
}

TEST(Correction, EndsAreMetExactlyAndOutsideIsRigid) {
  std::mt19937_64 rng(4);
  std::vector<StampedPose> tracked;
  Pose2 X;
  for (int i = 0; i < 50; ++i) {
    tracked.push_back({0.1 * i, X});
    X = X * Pose2::exp(Vec3(0.1, 0.0, 0.05 * std::sin(i)));
  }
  std::vector<PoseCorrection> c;
  for (const int i : {10, 25, 40}) {
    c.push_back({tracked[i].t_s, tracked[i].pose,
                 Pose2::exp(testing::random_tangent(rng, 0.3)) * tracked[i].pose});
  }
  const auto out = correct_trajectory(tracked, c);
  EXPECT_POSE_NEAR(out[10].pose, c[0].corrected, 1e-9);
  EXPECT_POSE_NEAR(out[25].pose, c[1].corrected, 1e-9);
  EXPECT_POSE_NEAR(out[40].pose, c[2].corrected, 1e-9);
  // Before the first passage the trajectory moves rigidly with it.
  EXPECT_POSE_NEAR(out[3].pose, c[0].corrected * c[0].tracked.between(tracked[3].pose), 1e-9);
  EXPECT_POSE_NEAR(out[45].pose, c[2].corrected * c[2].tracked.between(tracked[45].pose), 1e-9);
  // Between passages the path stays smooth: no jump larger than a few steps.
  for (std::size_t i = 1; i < out.size(); ++i) {
    EXPECT_LT((out[i].pose.translation() - out[i - 1].pose.translation()).norm(), 0.3);
  }
}

}  // namespace
}  // namespace rfidslam::tags
