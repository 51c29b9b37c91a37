#include "rfidslam/tags/tag_slam.hpp"

#include <gtest/gtest.h>

#include <random>

#include "rfidslam/core/errors.hpp"
#include "test_support.hpp"

namespace rfidslam::tags {
namespace {

// A robot driving `laps` times around a w x h rectangle in 0.1 m steps, with tags at the
// corners and edge midpoints. Odometry distance has noise and, on the first side (loose
// ground: the wheels spin), over-reports by `slip_error`; the heading may drift by
// `yaw_error_per_m`. Passages carry the covariance accumulated since the previous tag from
// the per-step distance and yaw noise (yaw_sigma_per_step).
struct Scenario {
  std::vector<StampedPose> truth;
  std::vector<StampedPose> tracked;
  TagPassages passages;
  std::map<std::uint64_t, Vec2> tag_truth;
};

Scenario drive_rectangle(double w, double h, int laps, double slip_error, double sigma_per_m,
                         std::uint64_t seed, double yaw_error_per_m = 0.0,
                         double yaw_sigma_per_step = 1e-3, double slip_sigma_per_m = 0.0,
                         double yaw_noise_per_step = 0.0) {
  const std::vector<Vec2> corners{{0, 0}, {w, 0}, {w, h}, {0, h}};
  std::vector<Vec2> tags;
  for (int i = 0; i < 4; ++i) {
    tags.push_back(corners[i]);
    tags.push_back(0.5 * (corners[i] + corners[(i + 1) % 4]));
  }
  Scenario s;
  for (std::size_t i = 0; i < tags.size(); ++i) s.tag_truth[i + 1] = tags[i];
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double step = 0.1;
  Vec2 est = Vec2::Zero();
  double est_yaw_error = 0.0;
  Cov3 since = Cov3::Zero();
  double t = 0.0;
  for (int lap = 0; lap < laps; ++lap) {
    for (int side = 0; side < 4; ++side) {
      const Vec2 a = corners[side];
      const Vec2 b = corners[(side + 1) % 4];
      const double yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
      const int n = static_cast<int>(std::lround((b - a).norm() / step));
      for (int k = 0; k < n; ++k) {
        const Vec2 p = a + (b - a) * (static_cast<double>(k) / n);
        for (std::size_t i = 0; i < tags.size(); ++i) {
          if ((tags[i] - p).norm() < 1e-9) {
            const Pose2 tracked_pose(est, yaw + est_yaw_error);
            s.passages.push_back({TagId{i + 1}, t, {tracked_pose, Cov3::Zero()}, since});
            since = Cov3::Zero();
          }
        }
        s.truth.push_back({t, Pose2(p, yaw)});
        s.tracked.push_back({t, Pose2(est, yaw + est_yaw_error)});
        const double scale = side == 0 ? 1.0 + slip_error : 1.0;
        const double d = step * scale + sigma_per_m * std::sqrt(step) * normal(rng);
        const double heading = yaw + est_yaw_error;
        est += d * Vec2(std::cos(heading), std::sin(heading));
        est_yaw_error += yaw_error_per_m * step + yaw_noise_per_step * normal(rng);
        const Vec2 dir(std::cos(heading), std::sin(heading));
        // A slip detector flags the loose ground and inflates the distance covariance there.
        const double sigma = side == 0 ? sigma_per_m + slip_sigma_per_m : sigma_per_m;
        since.topLeftCorner<2, 2>() += sigma * sigma * step * dir * dir.transpose() +
                                       1e-6 * Mat2::Identity();
        since(2, 2) += yaw_sigma_per_step * yaw_sigma_per_step;
        t += 0.1;
      }
    }
  }
  return s;
}

double mean_tag_error(const std::vector<TagEstimate>& tags, const Scenario& s) {
  // Both frames start at the first tag (the gauge), which is at the origin in truth.
  double sum = 0.0;
  for (const TagEstimate& e : tags) sum += (e.position - s.tag_truth.at(e.tag.value)).norm();
  return sum / static_cast<double>(tags.size());
}

double mean_position_error(const std::vector<StampedPose>& est, const Scenario& s) {
  double sum = 0.0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    sum += (est[i].pose.translation() - s.truth[i].pose.translation()).norm();
  }
  return sum / static_cast<double>(est.size());
}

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
    return TagPassage{TagId{tag}, t, {Pose2(p, 0.0), Cov3::Zero()}, c};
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
  const Scenario s =
      drive_rectangle(10.0, 6.0, 3, 0.0, 0.01, 7, 0.0, yaw_sigma, 0.0, yaw_sigma);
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
