#include "rfidslam/tracking/tracker.hpp"

#include <gtest/gtest.h>

#include "synthetic_world.hpp"
#include "test_support.hpp"

namespace rfidslam::tracking {
namespace {

using testing::Command;
using testing::DriveOptions;

const std::vector<Command> kSquare{{0.4, 0.0, 4.0}, {0.0, kPi / 4, 2.0}, {0.4, 0.0, 2.5},
                                   {0.0, kPi / 4, 2.0}, {0.4, 0.0, 4.0}, {0.0, kPi / 4, 2.0},
                                   {0.4, 0.0, 2.5}};

TrackerConfig odometry_only() {
  return TrackerConfig{.use_scan_matching = false, .use_imu = false, .use_slip_detector = false};
}

TEST(Tracker, ExactTicksReproduceTheTrajectory) {
  const rfidslam::Run run = testing::drive(kSquare, Pose2(), DriveOptions{.scan_every = 0});
  const TrackResult r = track(run, odometry_only());
  ASSERT_EQ(r.poses.size(), run.wheel_ticks.size() - 1);
  EXPECT_EQ(r.odometry_source, "wheel_ticks");
  EXPECT_EQ(r.orientation_source, "encoders");
  EXPECT_POSE_NEAR(r.poses.back().estimate.pose, run.truth.back().pose, 2e-3);
  EXPECT_POSE_NEAR(r.poses.back().dead_reckoning, run.truth.back().pose, 2e-3);
}

TEST(Tracker, TheImuGivesTheTurnWhenTheTrackIsWrong) {
  const rfidslam::Run run = testing::drive(kSquare, Pose2(), DriveOptions{.scan_every = 0, .track_error = 0.15, .imu = true});
  TrackerConfig with_imu = odometry_only();
  with_imu.use_imu = true;
  const TrackResult r = track(run, with_imu);
  EXPECT_EQ(r.orientation_source, "imu");
  EXPECT_POSE_NEAR(r.poses.back().estimate.pose, run.truth.back().pose, 5e-3);
  const Pose2 dr = r.poses.back().dead_reckoning;
  EXPECT_GT(std::abs(wrap_angle(dr.yaw() - run.truth.back().pose.yaw())), 0.3);
}

TEST(Tracker, DetectedSlipSetsTheDistanceToZero) {
  const std::vector<Command> cmds{{0.4, 0.0, 2.0}, {0.4, 0.0, 1.5, true}, {0.4, 0.0, 2.0}};
  // The spinning front-left wheel also fakes a turn: the IMU gives the true one.
  const rfidslam::Run run = testing::drive(cmds, Pose2(), DriveOptions{.scan_every = 0, .imu = true});
  const SlipModel model{.kind = SlipModel::Kind::kThreshold, .window_s = 0.1, .threshold_m_s = 0.1};
  const TrackResult with = track(run, TrackerConfig{.use_scan_matching = false}, &model);
  TrackerConfig no_detector{.use_scan_matching = false, .use_slip_detector = false};
  const TrackResult without = track(run, no_detector, &model);
  EXPECT_NEAR(with.poses.back().estimate.pose.x(), run.truth.back().pose.x(), 0.06);
  EXPECT_GT(without.poses.back().estimate.pose.x() - run.truth.back().pose.x(), 0.5);
  ASSERT_EQ(with.slips.size(), 1u);
  EXPECT_NEAR(with.slips[0].t_begin_s, 2.0, 0.1);
  EXPECT_NEAR(with.slips[0].t_end_s, 3.5, 0.1);
  EXPECT_NEAR(with.slips[0].wheel_distance_m, 0.6 + 0.45 / 4, 0.05);  // + the spin
  // The ignored distance shows up as uncertainty along the heading.
  EXPECT_GT(with.poses.back().estimate.cov(0, 0), without.poses.back().estimate.cov(0, 0) + 0.1);
}

TEST(Tracker, TagPassagesCarryDisplacementAndCovarianceSinceThePreviousTag) {
  rfidslam::Run run = testing::drive({{0.5, 0.0, 8.0}}, Pose2(), DriveOptions{.scan_every = 0});
  for (double t : {1.0, 1.1, 1.2}) run.hf_reads.push_back({t, TagId{7}});
  for (double t : {5.0, 5.2}) run.hf_reads.push_back({t, TagId{9}});
  run.hf_reads.push_back({7.0, TagId{7}});
  TrackerConfig config = odometry_only();
  const std::vector<TagPassage> p = track_tag_passages(run, config);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].tag, TagId{7});
  EXPECT_EQ(p[0].reads, 3u);
  EXPECT_NEAR(p[0].t_s, 1.1, 1e-12);
  EXPECT_FALSE(p[0].previous_tag.has_value());
  EXPECT_EQ(p[1].previous_tag, TagId{7});
  EXPECT_NEAR(p[1].pose.pose.x(), 0.5 * 5.1, 2e-3);
  EXPECT_NEAR(p[1].displacement.x(), 0.5 * 4.0, 2e-3);
  // Straight line: var_x since the tag = sigma_d^2 * distance (+ the per-step floors).
  const MotionNoise& n = config.motion;
  const double steps = 4.0 / 0.02;
  EXPECT_NEAR(p[1].displacement_cov(0, 0),
              n.sigma_d_m_per_sqrt_m * n.sigma_d_m_per_sqrt_m * 2.0 + (steps + 1) * n.min_sigma_d_m * n.min_sigma_d_m,
              1e-6);
  EXPECT_LT(p[1].displacement_cov(0, 0), p[1].pose.cov(0, 0));
  EXPECT_NEAR(p[2].displacement.x(), 0.5 * 1.9, 2e-3);
}

TEST(Tracker, ScanMatchingRemovesMostOdometryDrift) {
  const std::vector<testing::Segment> room = testing::small_room();
  const std::vector<Command> loop{{0.4, 0.0, 8.0}, {0.0, kPi / 4, 2.0}, {0.4, 0.0, 3.0},
                                  {0.0, kPi / 4, 2.0}, {0.4, 0.0, 8.0}};
  const rfidslam::Run run = testing::drive(loop, Pose2(-2.3, -1.5, 0.0),
                                 DriveOptions{.scan_every = 10, .wheel_scale_error = 0.05, .track_error = 0.08, .walls = &room});
  const TrackResult r = track(run, TrackerConfig{.use_imu = false});
  EXPECT_GT(r.count(ScanStatus::kMatched), r.scans.size() * 8 / 10);
  const Pose2& truth = run.truth.back().pose;
  const double dr_error = (r.poses.back().dead_reckoning.translation() - truth.translation()).norm();
  const double error = (r.poses.back().estimate.pose.translation() - truth.translation()).norm();
  EXPECT_GT(dr_error, 0.5);
  EXPECT_LT(error, 0.1) << "dead reckoning error " << dr_error;
}

TEST(Tracker, ScansWithManyFarReadingsAreSkipped) {
  const std::vector<testing::Segment> far_walls{{{3.9, -50}, {3.9, 50}}};  // one wall ahead
  const rfidslam::Run run = testing::drive({{0.2, 0.0, 1.0}}, Pose2(), DriveOptions{.walls = &far_walls});
  const TrackResult r = track(run, TrackerConfig{.use_imu = false});
  EXPECT_EQ(r.count(ScanStatus::kSkippedFar), r.scans.size());
  EXPECT_GT(r.scans.front().far_fraction, 0.5);
}

TEST(Tracker, BadStreamsGiveClearErrors) {
  const std::vector<testing::Segment> room = testing::test_room();
  rfidslam::Run run = testing::drive({{0.2, 0.0, 1.0}}, Pose2(-3.0, 0.0, 0.0), DriveOptions{.walls = &room});
  const auto error_of = [](const rfidslam::Run& r) {
    try {
      track(r, TrackerConfig{});
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  rfidslam::Run backwards = run;
  backwards.scans[3].t_s = backwards.scans[1].t_s;
  EXPECT_NE(error_of(backwards).find("scans: record 3: time goes backwards"), std::string::npos);
  rfidslam::Run nan_range = run;
  nan_range.scans[2].ranges_m[100] = std::nanf("");
  EXPECT_NE(error_of(nan_range).find("beam 100: range is NaN"), std::string::npos);
  rfidslam::Run no_odometry = run;
  no_odometry.wheel_ticks.clear();
  EXPECT_NE(error_of(no_odometry).find("neither wheel ticks nor odometry"), std::string::npos);
  rfidslam::Run ticks_back = run;
  ticks_back.wheel_ticks[5].t_s = -1.0;
  EXPECT_NE(error_of(ticks_back).find("wheel ticks: record 5: time goes backwards"), std::string::npos);
}

TEST(Tracker, PoseOdometryOfALogIsFollowed) {
  rfidslam::Run run;
  for (int i = 0; i <= 20; ++i) {
    run.odometry.push_back({0.5 * i, Pose2(0.1 * i, 0.0, 0.0) * Pose2(0.0, 0.0, 0.05 * i)});
  }
  const TrackResult r = track(run, odometry_only());
  EXPECT_EQ(r.odometry_source, "odometry_poses");
  EXPECT_POSE_NEAR(r.poses.back().estimate.pose, run.odometry.back().pose, 1e-9);
}

}  // namespace
}  // namespace rfidslam::tracking
