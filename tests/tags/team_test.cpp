#include "rfidslam/tags/team.hpp"

#include <gtest/gtest.h>

#include "rectangle_scenario.hpp"
#include "rfidslam/tags/routes.hpp"
#include "test_support.hpp"

namespace rfidslam::tags {
namespace {

// The robot's log as it would be in a frame whose origin lies at `origin` of robot A's frame.
RobotLog in_frame_at(const std::string& name,
                     const Scenario& s,
                     const Vec2& origin,
                     std::uint64_t tag_id_shift = 0) {
  RobotLog log{name, s.tracked, s.passages};
  for (StampedPose& p : log.tracked) {
    p.pose = Pose2(p.pose.translation() - origin, p.pose.yaw());
  }
  for (TagPassage& p : log.passages) {
    p.pose.pose = Pose2(p.pose.pose.translation() - origin, p.pose.pose.yaw());
    p.tag.value += tag_id_shift;
  }
  return log;
}

TEST(Team, MergingTwoRunsWithAKnownOffsetRecoversIt) {
  const Scenario a = drive_rectangle(12.0, 8.0, 2, 0.2, 0.05, 11, 0.0, 1e-3, 0.5);
  const Scenario b = drive_rectangle(12.0, 8.0, 2, 0.2, 0.05, 12, 0.0, 1e-3, 0.5);
  const Vec2 origin_b(5.0, -3.0);
  const TeamSlamResult r =
      run_team_tag_slam({in_frame_at("a", a, Vec2::Zero()), in_frame_at("b", b, origin_b)}, {});
  ASSERT_EQ(r.groups.size(), 1u);
  EXPECT_LT((r.initial_offset[1] - origin_b).norm(), 0.5);
  ASSERT_TRUE(r.group_solve[0].solved) << r.group_solve[0].message;
  // The merged map is as accurate as a single robot's.
  const TagSlamResult single = run_tag_slam(a.tracked, a.passages, {});
  const double single_error = mean_position_error(single.corrected, a);
  EXPECT_LT(mean_position_error(r.corrected[0], a), single_error + 0.05);
  EXPECT_LT(mean_position_error(r.corrected[1], b), single_error + 0.1);
  EXPECT_LT(mean_tag_error(r.group_tags[0], a), 0.3);
  EXPECT_TRUE(r.notes.empty());
}

TEST(Team, RunsSharingNoTagAreReportedAsSeparateMaps) {
  const Scenario a = drive_rectangle(8.0, 6.0, 2, 0.1, 0.05, 13);
  const TeamSlamResult r = run_team_tag_slam(
      {in_frame_at("a", a, Vec2::Zero()), in_frame_at("c", a, Vec2(1.0, 1.0), 100)}, {});
  ASSERT_EQ(r.groups.size(), 2u);
  EXPECT_EQ(r.group_of_robot[1], 1u);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.back().find("share no tag"), std::string::npos);
  EXPECT_NE(r.notes.back().find("[a] [c]"), std::string::npos) << r.notes.back();
}

TEST(Team, NonlinearVariantMergesToo) {
  const Scenario a = drive_rectangle(10.0, 6.0, 2, 0.1, 0.03, 15, 0.0, 1e-4);
  const Scenario b = drive_rectangle(10.0, 6.0, 2, 0.1, 0.03, 16, 0.0, 1e-4);
  TagSlamConfig config;
  config.variant = Variant::kNonlinear;
  const TeamSlamResult r = run_team_tag_slam(
      {in_frame_at("a", a, Vec2::Zero()), in_frame_at("b", b, Vec2(-2.0, 4.0))}, config);
  ASSERT_TRUE(r.group_solve.at(0).solved) << r.group_solve[0].message;
  EXPECT_LT(mean_position_error(r.corrected[1], b), mean_position_error(b.tracked, b) + 0.1);
}

TEST(Routes, ShortestRouteAlongTheRectangle) {
  const Scenario s = drive_rectangle(12.0, 8.0, 1, 0.0, 0.0, 1);
  std::vector<TagEstimate> tags;
  for (const auto& [id, p] : s.tag_truth) tags.push_back({TagId{id}, p});
  const std::vector<TagLink> links = tag_links({s.passages});
  EXPECT_EQ(links.size(), 7u);  // one lap: the ring is open between the last and first tag
  const auto route = route_along_tags(tags, links, Vec2(0.2, -0.5), Vec2(12.3, 8.4));
  ASSERT_TRUE(route.has_value());
  EXPECT_EQ(route->steps.front().tag.value, 1u);
  EXPECT_EQ(route->steps.back().tag.value, 5u);  // the far corner
  EXPECT_NEAR(route->length_m, 20.0, 1e-9);
  EXPECT_NEAR(route->steps.front().heading_deg, 0.0, 1e-9);
  EXPECT_NEAR(route->steps.front().distance_m, 6.0, 1e-9);
  EXPECT_NEAR(route->goal_distance_m, 0.5, 1e-9);
  // From the far corner back, the open link forces the way round by the right side.
  const auto back = route_along_tags(tags, links, Vec2(0.0, 8.0), Vec2(0.0, 0.0));
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(back->length_m, 40.0 - 8.0, 1e-9);
}

TEST(Routes, UnlinkedTagsGiveNoRoute) {
  const std::vector<TagEstimate> tags{{TagId{1}, Vec2(0, 0)}, {TagId{2}, Vec2(5, 0)}};
  EXPECT_FALSE(route_along_tags(tags, {}, Vec2(0, 0), Vec2(5, 0)).has_value());
  EXPECT_FALSE(route_along_tags({}, {}, Vec2(0, 0), Vec2(5, 0)).has_value());
}

}  // namespace
}  // namespace rfidslam::tags
