// Fingerprints from inquiries, odometry at inquiries, and their combination (Eq. 2-3), each
// against a hand-computed example.
#include "rfidslam/fingerprints/fingerprint.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "rfidslam/fingerprints/synthetic.hpp"
#include "test_data.hpp"

namespace rfidslam::fingerprints {
namespace {

using testing::counts;
using testing::fingerprint;

OdometrySample sample(double travel_m, double rotation_rad) {
  return {.t_s = 0.0, .pose = {}, .travel_m = travel_m, .rotation_rad = rotation_rad};
}

TEST(CombinationWeight, MatchesEquationThreeByHand) {
  // dd = 0.5 m, dr = 0.1 rad: d = 0.25 / 1 + 0.01 / (pi/6)^2 = 0.286476, w = exp(-d/2).
  EXPECT_NEAR(combination_weight(sample(10.5, 0.2), sample(10.0, 0.1), {}), 0.86654796796961,
              1e-12);
  EXPECT_DOUBLE_EQ(combination_weight(sample(3.0, 1.0), sample(3.0, 1.0), {}), 1.0);
}

TEST(CombinationWeight, IsZeroBeyondEitherThreshold) {
  EXPECT_DOUBLE_EQ(combination_weight(sample(2.0, 0.0), sample(1.0, 0.0), {}), std::exp(-0.5));
  EXPECT_EQ(combination_weight(sample(2.01, 0.0), sample(1.0, 0.0), {}), 0.0);
  EXPECT_EQ(combination_weight(sample(0.0, deg_to_rad(30.5)), sample(0.0, 0.0), {}), 0.0);
}

TEST(CombineFingerprints, SumsWeightedPrecedingCountsByHand) {
  const std::vector<Fingerprint> raw = {
      fingerprint(0.0, 0.0, {counts({{1, 2.0}})}),
      fingerprint(0.5, 0.0, {counts({{1, 1.0}, {2, 3.0}})}),
      fingerprint(2.0, 0.0, {counts({{2, 1.0}})}),
  };
  const std::vector<Fingerprint> g = combine_fingerprints(raw, {});
  ASSERT_EQ(g.size(), 3u);
  ASSERT_EQ(g[0].antennas[0].size(), 1u);
  EXPECT_DOUBLE_EQ(g[0].antennas[0][0].weight, 2.0);
  // g_1 = exp(-0.5 * 0.25) f_0 + f_1; f_2 is in the future and not used.
  ASSERT_EQ(g[1].antennas[0].size(), 2u);
  EXPECT_NEAR(g[1].antennas[0][0].weight, 2.764993805169191, 1e-12);
  EXPECT_DOUBLE_EQ(g[1].antennas[0][1].weight, 3.0);
  // g_2: f_1 lies 1.5 m back, beyond theta_d.
  ASSERT_EQ(g[2].antennas[0].size(), 1u);
  EXPECT_DOUBLE_EQ(g[2].antennas[0][0].weight, 1.0);
}

rfidslam::Run two_antenna_run() {
  rfidslam::Run run;
  run.info.robot_description.T_robot_uhf_antennas = {Pose2(), Pose2(0, 0, 1.0)};
  run.odometry = {{0.0, Pose2(0, 0, 0)}, {1.0, Pose2(1, 0, 0)}, {2.0, Pose2(1, 1, kPi / 2)}};
  UhfInquiry q0{.t_s = 0.5, .antennas = {}};
  q0.antennas.push_back({.antenna = 1, .tags = {{TagId{7}, 2}, {TagId{3}, 1}, {TagId{7}, 1}}});
  q0.antennas.push_back({.antenna = 0, .tags = {{TagId{4}, 0}}});
  UhfInquiry q1{.t_s = 1.5, .antennas = {}};  // an inquiry without any tag
  run.uhf_inquiries = {q0, q1};
  return run;
}

TEST(MakeFingerprints, AddsRepeatedTagsDropsZeroCountsKeepsEmptyInquiries) {
  const rfidslam::Run run = two_antenna_run();
  const auto odo = odometry_at_inquiries(run);
  const auto f = make_fingerprints(run, antenna_count(run), odo);
  ASSERT_EQ(f.size(), 2u);
  ASSERT_EQ(f[0].antennas.size(), 2u);
  EXPECT_TRUE(f[0].antennas[0].empty());
  ASSERT_EQ(f[0].antennas[1].size(), 2u);
  EXPECT_EQ(f[0].antennas[1][0].tag, TagId{3});
  EXPECT_DOUBLE_EQ(f[0].antennas[1][1].weight, 3.0);
  EXPECT_EQ(distinct_tags(f[0]), 2u);
  EXPECT_EQ(distinct_tags(f[1]), 0u);
}

TEST(MakeFingerprints, UnknownAntennaIsAClearError) {
  rfidslam::Run run = two_antenna_run();
  run.uhf_inquiries[1].antennas.push_back({.antenna = 5, .tags = {{TagId{1}, 1}}});
  const auto odo = odometry_at_inquiries(run);
  try {
    make_fingerprints(run, antenna_count(run), odo);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("inquiry 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("antenna 5 is unknown"), std::string::npos) << e.what();
  }
}

TEST(CombineRun, IsMakeThenCombineBitwiseAcrossItsBlocks) {
  // combine_run forms raw fingerprints per block of 4096 inquiries (session 9); the windows of
  // Eq. (2) cross the block boundaries (0.25 m apart, theta_d 1 m), and turns end some early.
  const rfidslam::Run run = synthetic_uhf_run(SyntheticConfig{.seed = 2, .inquiries = 4400});
  const auto odo = odometry_at_inquiries(run);
  ASSERT_NE(combination_weight(odo[4096], odo[4093], {}), 0.0);
  const std::size_t antennas = antenna_count(run);
  const std::vector<Fingerprint> raw = make_fingerprints(run, antennas, odo);
  const std::vector<Fingerprint> expected = combine_fingerprints(raw, {});
  const CombinedRun got = combine_run(run, antennas, odo, {});
  std::size_t empty = 0;
  for (const Fingerprint& f : raw) empty += distinct_tags(f) == 0;
  EXPECT_EQ(got.empty_inquiries, empty);
  ASSERT_EQ(got.combined.size(), expected.size());
  std::size_t entries = 0;
  for (std::size_t t = 0; t < expected.size(); ++t) {
    EXPECT_EQ(got.combined[t].inquiry, t);
    EXPECT_EQ(got.combined[t].odometry.travel_m, expected[t].odometry.travel_m);
    ASSERT_EQ(got.combined[t].antennas.size(), antennas);
    for (std::size_t a = 0; a < antennas; ++a) {
      const SparseCounts& x = got.combined[t].antennas[a];
      const SparseCounts& y = expected[t].antennas[a];
      ASSERT_EQ(x.size(), y.size()) << "fingerprint " << t << " antenna " << a;
      for (std::size_t n = 0; n < x.size(); ++n) {
        EXPECT_EQ(x[n].tag, y[n].tag);
        EXPECT_EQ(x[n].weight, y[n].weight);  // bitwise: the same sums in the same order
      }
      entries += x.size();
    }
  }
  EXPECT_GT(entries, 100u * expected.size());
}

TEST(CombineRun, UnknownAntennaIsTheSameClearError) {
  rfidslam::Run run = two_antenna_run();
  run.uhf_inquiries[1].antennas.push_back({.antenna = 5, .tags = {{TagId{1}, 1}}});
  const auto odo = odometry_at_inquiries(run);
  try {
    combine_run(run, antenna_count(run), odo, {});
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("inquiry 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("antenna 5 is unknown"), std::string::npos) << e.what();
  }
  EXPECT_EQ(combine_run(two_antenna_run(), 2, odo, {}).empty_inquiries, 1u);
}

TEST(AntennaCount, FromDescriptionOrLargestIndexAndErrorWithoutInquiries) {
  rfidslam::Run run = two_antenna_run();
  EXPECT_EQ(antenna_count(run), 2u);
  run.info.robot_description.T_robot_uhf_antennas.clear();
  EXPECT_EQ(antenna_count(run), 2u);  // largest index seen is 1
  run.uhf_inquiries.clear();
  EXPECT_THROW(antenna_count(run), std::invalid_argument);
}

TEST(OdometryAtInquiries, InterpolatesPoseTravelAndRotationByHand) {
  const auto odo = odometry_at_inquiries(two_antenna_run());
  ASSERT_EQ(odo.size(), 2u);
  EXPECT_NEAR(odo[0].pose.x(), 0.5, 1e-12);
  EXPECT_NEAR(odo[0].travel_m, 0.5, 1e-12);
  EXPECT_NEAR(odo[1].pose.x(), 1.0, 1e-12);
  EXPECT_NEAR(odo[1].pose.y(), 0.5, 1e-12);
  EXPECT_NEAR(odo[1].pose.yaw(), kPi / 4, 1e-12);
  EXPECT_NEAR(odo[1].travel_m, 1.5, 1e-12);
  EXPECT_NEAR(odo[1].rotation_rad, kPi / 4, 1e-12);
}

TEST(OdometryAtInquiries, FindsTheSampleInAnyInquiryOrder) {
  // Session 8 walks forward from the previous inquiry's sample: inquiries in order, backwards,
  // repeated, far ahead (beyond the walk) and on samples must all interpolate x = t.
  rfidslam::Run run;
  for (int k = 0; k <= 100; ++k) run.odometry.push_back({double(k), Pose2(double(k), 0, 0)});
  for (const double t : {0.0, 0.25, 0.5, 3.75, 3.75, 2.5, 60.5, 61.0, 10.125, 100.0, 99.5, 0.0}) {
    run.uhf_inquiries.push_back(UhfInquiry{.t_s = t});
  }
  const auto odo = odometry_at_inquiries(run);
  ASSERT_EQ(odo.size(), run.uhf_inquiries.size());
  for (std::size_t k = 0; k < odo.size(); ++k) {
    const double t = run.uhf_inquiries[k].t_s;
    EXPECT_NEAR(odo[k].pose.x(), t, 1e-12) << "inquiry " << k;
    EXPECT_NEAR(odo[k].travel_m, t, 1e-12) << "inquiry " << k;
  }
}

TEST(OdometryAtInquiries, ErrorsOutsideTheStreamOrWithoutOdometry) {
  rfidslam::Run run = two_antenna_run();
  run.uhf_inquiries[1].t_s = 3.5;
  EXPECT_THROW(odometry_at_inquiries(run), std::invalid_argument);
  run.odometry.clear();
  EXPECT_THROW(odometry_at_inquiries(run), std::invalid_argument);
}

TEST(OdometryAtInquiries, IntegratesWheelTicksByHand) {
  rfidslam::Run run;
  run.info.robot_description.ticks_per_metre = 1000.0;
  run.info.robot_description.track_width_m = 0.5;
  // 1 m straight, then left -0.25 m, right +0.25 m: a turn in place of 0.5 / 0.5 = 1 rad.
  run.wheel_ticks = {{0.0, {0, 0, 0, 0}},
                     {1.0, {1000, 1000, 1000, 1000}},
                     {2.0, {750, 1250, 750, 1250}}};
  run.uhf_inquiries = {UhfInquiry{.t_s = 2.0}};
  const auto odo = odometry_at_inquiries(run);
  EXPECT_NEAR(odo[0].pose.x(), 1.0, 1e-12);
  EXPECT_NEAR(odo[0].pose.y(), 0.0, 1e-12);
  EXPECT_NEAR(odo[0].pose.yaw(), 1.0, 1e-12);
  EXPECT_NEAR(odo[0].travel_m, 1.0, 1e-12);
  EXPECT_NEAR(odo[0].rotation_rad, 1.0, 1e-12);
}

}  // namespace
}  // namespace rfidslam::fingerprints
