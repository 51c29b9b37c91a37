// TUM trajectories: round trip, the evo layout, 3D input, bad input.
#include "rfidslam/io/tum_io.hpp"

#include <gtest/gtest.h>

#include <random>

#include "io_test_util.hpp"
#include "rfidslam/io/text_reader.hpp"
#include "test_support.hpp"

namespace rfidslam::io {
namespace {

TEST(TumIo, RoundTripKeepsPoses) {
  std::mt19937_64 rng(31);
  std::vector<StampedPose> poses;
  for (int i = 0; i < testing::kTrials; ++i) poses.push_back({0.05 * i, testing::random_pose(rng)});
  const std::vector<StampedPose> back = parse_tum(format_tum(poses));
  ASSERT_EQ(back.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(back[i].t_s, poses[i].t_s);
    EXPECT_POSE_NEAR(back[i].pose, poses[i].pose, 1e-14);
  }
}

TEST(TumIo, WritesEightColumnsWithZAndQuaternionAboutZ) {
  const std::string text = format_tum({{1.5, Pose2(1, 2, kPi / 2)}});
  EXPECT_EQ(text, "# timestamp tx ty tz qx qy qz qw\n1.5 1 2 0 0 0 " +
                      format_real(std::sin(kPi / 4)) + " " + format_real(std::cos(kPi / 4)) + "\n");
}

TEST(TumIo, ReadsThreeDimensionalFilesAsPlanar) {
  // Rotation of 0.3 rad about z, with z = 5 and a tiny roll: heading stays 0.3.
  const double c = std::cos(0.15), s = std::sin(0.15);
  const std::string line = "0 1 2 5 0.0 0.0 " + format_real(s) + " " + format_real(c) + "\n";
  const auto poses = parse_tum("# header\n\n" + line);
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_POSE_NEAR(poses[0].pose, Pose2(1, 2, 0.3), 1e-12);
}

TEST(TumIo, FileRoundTripIsAtomic) {
  const TempDir dir;
  write_tum(dir.path() / "t.tum", {{0, Pose2()}, {1, Pose2(1, 0, 0)}});
  EXPECT_EQ(read_tum(dir.path() / "t.tum").size(), 2u);
  EXPECT_THROW(write_tum(dir.path() / "bad.tum", {{std::nan(""), Pose2()}}), IoError);
  EXPECT_EQ(file_names(dir.path()), std::vector<std::string>{"t.tum"});
}

TEST(TumIo, RejectsBadLines) {
  const std::pair<const char*, const char*> cases[] = {
      {"0 1 2 0 0 0 0\n", "t.tum:1: qw: missing value"},
      {"0 1 2 0 0 0 0 1 9\n", "t.tum:1: unexpected extra value '9'"},
      {"0 1 two 0 0 0 0 1\n", "t.tum:1: y: 'two' is not a number"},
      {"0 1 2 0 0 0 0 inf\n", "t.tum:1: qw: 'inf' is not finite"},
      {"0 1 2 0 0 0 0 0\n", "t.tum:1: quaternion: norm is 0, expected 1"},
      {"1 0 0 0 0 0 0 1\n0.5 0 0 0 0 0 0 1\n", "t.tum:2: t: time goes backwards: 0.5 after 1"},
  };
  for (const auto& [text, message] : cases) {
    SCOPED_TRACE(text);
    expect_io_error([&] { parse_tum(text, "t.tum"); }, message);
  }
}

}  // namespace
}  // namespace rfidslam::io
