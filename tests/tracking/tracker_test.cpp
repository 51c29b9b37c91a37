#include "rfidslam/tracking/tracker.hpp"

#include <gtest/gtest.h>

#include <algorithm>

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

// The session-2 failure in the simulated buildings: matching a scan against a map that ends
// where the robot drives on pulls the pose back (the points beyond the map's end fit better
// one step behind). Fused with the already-corrected estimate, the lag added up and no
// keyframe was made because the estimate never moved a keyframe distance; now each match is
// fused with the odometry since the keyframe and checked against it.
TEST(Tracker, ScanMatchingDoesNotLagBehindInACorridor) {
  const std::vector<testing::Segment> corridor = testing::test_corridor();
  const rfidslam::Run run = testing::drive({{0.4, 0.0, 20.0}}, Pose2(-20.0, 0.0, 0.0),
                                           DriveOptions{.imu = true, .walls = &corridor});
  TrackerConfig session2;
  session2.match_gate_chi2 = 0.0;
  session2.fuse_match_with_odometry = false;
  session2.keyframe_on_odometry_travel = false;
  const auto final_error = [&](const TrackerConfig& config) {
    const TrackResult r = track(run, config);
    EXPECT_GT(r.count(ScanStatus::kMatched), r.scans.size() / 2);
    return (r.poses.back().estimate.pose.translation() - run.truth.back().pose.translation()).norm();
  };
  const double now = final_error(TrackerConfig{});
  const double before = final_error(session2);
  EXPECT_LT(now, 0.1);
  EXPECT_LT(now, 0.5 * before) << "session 2's fusion: " << before << " m";
}

// A scan that does not belong where the odometry says (here: one taken 0.15 m further on)
// matches well against the map, but far outside the odometry's covariance: it is rejected.
TEST(Tracker, MatchesThatDisagreeWithOdometryAreGated) {
  const std::vector<testing::Segment> room = testing::small_room();
  rfidslam::Run run = testing::drive({{0.2, 0.0, 3.0}}, Pose2(-2.0, -1.0, 0.0),
                                     DriveOptions{.imu = true, .walls = &room});
  const std::size_t k = run.scans.size() / 2;
  const Pose2 start(-2.0, -1.0, 0.0);
  std::size_t j = 0;
  while (run.truth[j].t_s < run.scans[k].t_s - 1e-3) ++j;
  const Pose2 shifted = start * run.truth[j].pose * Pose2(0.15, 0.0, 0.0);
  LaserScan wrong = testing::make_scan(room, shifted, run.info.robot_description.T_robot_laser);
  wrong.t_s = run.scans[k].t_s;
  run.scans[k] = wrong;
  const TrackResult gated = track(run, TrackerConfig{});
  EXPECT_TRUE(gated.scans[k].gated);
  EXPECT_EQ(gated.scans[k].status, ScanStatus::kRejected);
  EXPECT_GT(gated.scans[k].innovation_nis, 16.27);
  EXPECT_NEAR(gated.scans[k].match_relative.pose.x() - gated.scans[k].odometry_relative.pose.x(),
              0.15, 0.03);
  const TrackResult open = track(run, TrackerConfig{.match_gate_chi2 = 0.0});
  EXPECT_EQ(open.scans[k].status, ScanStatus::kMatched);
  // The accepted outlier moves the estimate, the gated one does not.
  const auto error_at = [&](const TrackResult& r) {
    return (r.poses[k].estimate.pose.translation() - run.truth[j].pose.translation()).norm();
  };
  EXPECT_LT(error_at(gated), 0.02);
  EXPECT_GT(error_at(open), 0.03);
}

// TrackerConfig::heading_from_imu: the IMU's yaw is the world heading, the start pose gives
// only the position; otherwise the IMU is aligned with the start pose's yaw.
TEST(Tracker, TheImuYawIsTheAbsoluteHeadingWhenAsked) {
  rfidslam::Run run;
  run.info.robot_description.ticks_per_metre = 1000.0;
  run.info.robot_description.track_width_m = 0.4;
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.02 * k;
    WheelTicks ticks{.t_s = t};
    for (std::size_t w = 0; w < 4; ++w) ticks.ticks[w] = 4 * k;  // 0.2 m/s straight ahead
    run.wheel_ticks.push_back(ticks);
    run.imu.push_back({t, 0.7, 0.0});
  }
  TrackerConfig config{.use_scan_matching = false, .use_slip_detector = false, .start_pose = Pose2(1.0, 2.0, 0.0)};
  const TrackResult aligned = track(run, config);
  EXPECT_EQ(aligned.orientation_source, "imu");
  EXPECT_NEAR(aligned.poses.back().estimate.pose.yaw(), 0.0, 1e-9);
  EXPECT_NEAR(aligned.poses.back().estimate.pose.x(), 1.4, 1e-3);
  config.heading_from_imu = true;
  const TrackResult absolute = track(run, config);
  EXPECT_EQ(absolute.orientation_source, "imu_absolute");
  EXPECT_NEAR(absolute.start_pose.yaw(), 0.7, 1e-12);
  EXPECT_NEAR(absolute.poses.back().estimate.pose.yaw(), 0.7, 1e-9);
  EXPECT_NEAR(absolute.poses.back().estimate.pose.x(), 1.0 + 0.4 * std::cos(0.7), 1e-3);
  EXPECT_NEAR(absolute.poses.back().estimate.pose.y(), 2.0 + 0.4 * std::sin(0.7), 1e-3);
  config.use_imu = false;  // no IMU heading to take: the start pose as it is
  EXPECT_NEAR(track(run, config).start_pose.yaw(), 0.0, 1e-12);
}

// The benchmark's synthetic room (session 3: the gate rejected 44 % of its matches). Its truth
// then drove sideways, which encoders cannot see; a skid-steered robot that drives along its
// heading, with the same 2 % scale error and an exact IMU, has almost no match gated.
TEST(Tracker, OdometryGateKeepsTheMatchesOfAConsistentDrive) {
  const std::vector<testing::Segment> room = testing::small_room();
  // A circle of radius 1.67 m around the room's block, one and a half times.
  const rfidslam::Run run = testing::drive({{0.2, 0.12, 80.0}}, Pose2(1.17, 0.0, kPi / 2),
                                           DriveOptions{.wheel_scale_error = 0.02, .imu = true, .walls = &room});
  const TrackResult r = track(run, TrackerConfig{});
  const auto gated = std::count_if(r.scans.begin(), r.scans.end(), [](const ScanLogEntry& e) { return e.gated; });
  EXPECT_LT(static_cast<double>(gated), 0.02 * static_cast<double>(r.scans.size()));
  EXPECT_GT(r.count(ScanStatus::kMatched), r.scans.size() * 9 / 10);
  EXPECT_LT((r.poses.back().estimate.pose.translation() - run.truth.back().pose.translation()).norm(), 0.05);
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
