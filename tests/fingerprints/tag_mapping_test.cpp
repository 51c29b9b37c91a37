// Tag mapping from poses and detections, against a hand-computed example.
#include "rfidslam/fingerprints/tag_mapping.hpp"

#include <gtest/gtest.h>

#include "test_data.hpp"

namespace rfidslam::fingerprints {
namespace {

using testing::counts;
using testing::fingerprint;

TEST(MapTags, CountWeightedMeanOfBoresightPointsByHand) {
  // Antenna 0 looks left (+90 deg), antenna 1 right. Robot at (0,0) and (2,0), heading +x.
  const std::vector<Pose2> antennas = {Pose2(0, 0, kPi / 2), Pose2(0, 0, -kPi / 2)};
  const std::vector<Fingerprint> raw = {
      fingerprint(0, 0, {counts({{7, 3.0}}), counts({{8, 1.0}})}),
      fingerprint(2, 0, {counts({{7, 1.0}}), {}}),
  };
  const std::vector<Pose2> poses = {Pose2(0, 0, 0), Pose2(2, 0, 0)};
  const auto tags = map_tags(raw, poses, antennas, FingerprintConfig{.tag_boresight_range_m = 1.0});
  ASSERT_EQ(tags.size(), 2u);
  EXPECT_EQ(tags[0].tag, TagId{7});
  // (3 * (0, 1) + 1 * (2, 1)) / 4 = (0.5, 1).
  EXPECT_NEAR(tags[0].position.x(), 0.5, 1e-12);
  EXPECT_NEAR(tags[0].position.y(), 1.0, 1e-12);
  EXPECT_EQ(tags[0].detections, 2u);
  EXPECT_DOUBLE_EQ(tags[0].reads, 4.0);
  EXPECT_NEAR(tags[1].position.y(), -1.0, 1e-12);
  EXPECT_THROW(map_tags(raw, {Pose2()}, antennas, {}), std::invalid_argument);
  EXPECT_THROW(map_tags(raw, poses, {Pose2()}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace rfidslam::fingerprints
