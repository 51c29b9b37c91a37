#include "rfidslam/tags/tag_slam.hpp"

#include <gtest/gtest.h>

#include <random>

#include "rectangle_scenario.hpp"
#include "rfidslam/core/errors.hpp"
#include "test_support.hpp"

namespace rfidslam::tags {
namespace {

TEST(TagGraph, LinearGraphHasOneVertexPerTagAndCountsLoops) {
  const Scenario s = drive_rectangle(10.0, 6.0, 2, 0.05, 0.02, 1);
  ASSERT_EQ(s.passages.size(), 16u);  // 8 tags, two laps
  const TagGraph g = build_linear_tag_graph(s.passages, {});
  EXPECT_EQ(g.graph.points().size(), 8u);
  EXPECT_EQ(g.graph.point_edges().size(), 15u);
  EXPECT_EQ(g.loop_closures, 8u);
  EXPECT_TRUE(g.graph.points().front().fixed);
}

TEST(TagGraph, AntennaCovarianceIsNarrowAlongTheHeading) {
  const TagGraphConfig config{.antenna_along_sigma_m = 0.02, .antenna_across_sigma_m = 0.2};
  const Cov2 C = antenna_covariance(kPi / 2.0, config);  // heading +y
  EXPECT_NEAR(C(1, 1), 0.02 * 0.02, 1e-12);
  EXPECT_NEAR(C(0, 0), 0.2 * 0.2, 1e-12);
  EXPECT_NEAR(C(0, 1), 0.0, 1e-12);
}

TEST(TagGraph, InvalidConfigNamesTheField) {
  TagGraphConfig config;
  config.antenna_across_sigma_m = -1.0;
  try {
    config.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("antenna_across_sigma_m"), std::string::npos);
  }
}

TEST(TagSlam, ClosedFormThreeTagLoop) {
  // Tags at (0,0), (1,0), (1,1) measured with unit covariance; the loop edge 3->1 disagrees by
  // (0.3, 0): Lu & Milios spreads it equally over the three equal edges.
  TagPassages passages;
  const auto passage = [](std::uint64_t tag, double t, Vec2 p, double var) {
    Cov3 c = Cov3::Zero();
    c.topLeftCorner<2, 2>() = var * Mat2::Identity();
    return make_passage(tag, t, Pose2(p, 0.0), c);
  };
  passages.push_back(passage(1, 0.0, {0, 0}, 0.0));
  passages.push_back(passage(2, 1.0, {1, 0}, 1.0));
  passages.push_back(passage(3, 2.0, {1, 1}, 1.0));
  passages.push_back(passage(1, 3.0, {0.3, 0}, 1.0));  // tracked drifted by 0.3 m in x
  TagSlamConfig config;
  config.graph.antenna_along_sigma_m = config.graph.antenna_across_sigma_m = 1e-6;
  config.graph.min_sigma_m = 1e-6;
  const TagSlamResult r = run_tag_slam({}, passages, config);
  ASSERT_TRUE(r.optimized) << r.solve.message;
  ASSERT_EQ(r.tags.size(), 3u);
  // Edge x-measurements 1, 0, -0.7 around the loop sum to 0.3: each edge absorbs -0.1.
  EXPECT_NEAR(r.tags[1].position.x(), 0.9, 1e-6);
  EXPECT_NEAR(r.tags[2].position.x(), 0.8, 1e-6);
  EXPECT_NEAR(r.tags[2].position.y(), 1.0, 1e-6);
}

TEST(TagSlam, LinearCorrectionReducesDriftOnALoop) {
  const Scenario s = drive_rectangle(12.0, 8.0, 3, 0.2, 0.05, 3, 0.0, 1e-3, 0.5);
  const TagSlamResult r = run_tag_slam(s.tracked, s.passages, {});
  ASSERT_TRUE(r.optimized) << r.solve.message;
  const double before = mean_position_error(s.tracked, s);
  const double after = mean_position_error(r.corrected, s);
  EXPECT_GT(before, 1.0) << "the scenario must drift";
  EXPECT_LT(after, 0.25 * before);
  EXPECT_LT(after, 0.4);
  EXPECT_LT(mean_tag_error(r.tags, s), 0.4);
  for (const TagEstimate& e : r.tags) {
    if (e.tag.value == 1) continue;  // the gauge
    EXPECT_GT(e.cov.trace(), 0.0);
  }
}

TEST(TagSlam, HuberKernelIsolatesAnUnmodelledSlip) {
  // Three accurate laps; midway the robot slips 1.5 m without the tracker noticing: one edge
  // is wrong far beyond its covariance, and least squares spreads that over the whole map.
  Scenario s = drive_rectangle(12.0, 8.0, 3, 0.0, 0.01, 5);
  const double t_slip = s.passages[s.passages.size() / 2].t_s - 0.5;
  const Vec2 slip(1.5, 0.0);
  for (TagPassage& p : s.passages) {
    if (p.t_s > t_slip) p.pose.pose = Pose2(p.pose.pose.translation() + slip, p.pose.pose.yaw());
  }
  for (StampedPose& p : s.tracked) {
    if (p.t_s > t_slip) p.pose = Pose2(p.pose.translation() + slip, p.pose.yaw());
  }
  const TagSlamResult plain = run_tag_slam(s.tracked, s.passages, {});
  TagSlamConfig huber;
  huber.optimizer.robust = {.type = graph::RobustKernelType::kHuber, .delta = 2.45};
  const TagSlamResult robust = run_tag_slam(s.tracked, s.passages, huber);
  ASSERT_TRUE(plain.optimized && robust.optimized) << robust.solve.message;
  EXPECT_GT(robust.solve.iterations, 1) << "the kernel must reweight after the linear solve";
  const double ls = mean_tag_error(plain.tags, s);
  EXPECT_GT(ls, 0.1) << "the slip must hurt least squares";
  EXPECT_LT(mean_tag_error(robust.tags, s), 0.5 * ls);
}

TEST(TagSlam, LinearAndNonlinearAgreeWhenTheImuIsExact) {
  const Scenario s = drive_rectangle(10.0, 6.0, 2, 0.1, 0.03, 5, 0.0, 1e-7);
  // With a point-like antenna both variants see the same displacement measurements.
  TagSlamConfig linear;
  linear.graph.antenna_along_sigma_m = linear.graph.antenna_across_sigma_m = 1e-3;
  TagSlamConfig nonlinear = linear;
  nonlinear.variant = Variant::kNonlinear;
  // The relative yaw is known almost exactly, as with a perfect IMU.
  nonlinear.graph.min_yaw_sigma_rad = 1e-5;
  const TagSlamResult a = run_tag_slam(s.tracked, s.passages, linear);
  const TagSlamResult b = run_tag_slam(s.tracked, s.passages, nonlinear);
  ASSERT_TRUE(a.optimized && b.optimized) << b.solve.message;
  ASSERT_EQ(a.tags.size(), b.tags.size());
  for (std::size_t i = 0; i < a.tags.size(); ++i) {
    EXPECT_LT((a.tags[i].position - b.tags[i].position).norm(), 0.01) << "tag " << i;
  }
  EXPECT_NEAR(mean_position_error(a.corrected, s), mean_position_error(b.corrected, s), 0.01);
}

TEST(TagSlam, NonlinearCorrectsAHeadingDrift) {
  // Without an IMU the tracked heading random-walks by 1 deg per 0.1 m step; the non-linear
  // variant estimates orientation and closes the loops.
  const double yaw_sigma = deg_to_rad(1.0);
  const Scenario s = drive_rectangle(10.0, 6.0, 3, 0.0, 0.01, 7, 0.0, yaw_sigma, 0.0, yaw_sigma);
  TagSlamConfig config;
  config.variant = Variant::kNonlinear;
  const TagSlamResult r = run_tag_slam(s.tracked, s.passages, config);
  ASSERT_TRUE(r.optimized) << r.solve.message;
  const double before = mean_position_error(s.tracked, s);
  const double after = mean_position_error(r.corrected, s);
  EXPECT_GT(before, 1.0) << "the scenario must drift";
  EXPECT_LT(after, 0.3 * before);
  EXPECT_LT(mean_tag_error(r.tags, s), 0.3 * before);
}

TEST(TagSlam, DegenerateRunsReturnTheTrackedTrajectoryWithANote) {
  const Scenario s = drive_rectangle(4.0, 4.0, 1, 0.05, 0.02, 9);
  const TagSlamResult none = run_tag_slam(s.tracked, {}, {});
  EXPECT_FALSE(none.optimized);
  ASSERT_EQ(none.notes.size(), 1u);
  EXPECT_NE(none.notes[0].find("no tag"), std::string::npos);
  EXPECT_EQ(none.corrected.size(), s.tracked.size());

  const TagSlamResult one = run_tag_slam(s.tracked, {s.passages.front()}, {});
  EXPECT_FALSE(one.optimized);
  EXPECT_NE(one.notes.at(0).find("one tag"), std::string::npos);

  const TagSlamResult chain = run_tag_slam(s.tracked, s.passages, {});  // one lap: no loop
  EXPECT_NE(chain.notes.at(0).find("no loop"), std::string::npos);
  EXPECT_LT(mean_position_error(chain.corrected, s) - mean_position_error(s.tracked, s), 1e-6);
}

}  // namespace
}  // namespace rfidslam::tags
