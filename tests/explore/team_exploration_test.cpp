// Team exploration scenarios on small generated floor plans with fixed seeds.
#include "rfidslam/explore/team_exploration.hpp"

#include <gtest/gtest.h>

#include "rfidslam/world/generator.hpp"

namespace rfidslam::explore {
namespace {

world::World small_world(std::uint64_t seed) {
  world::FloorPlanConfig plan{.free_area_m2 = 120.0, .seed = seed};
  return world::generate_floor_plan(plan);
}

ExploreConfig team_config(int robots, Coordination mode) {
  ExploreConfig c;
  c.robots = robots;
  c.coordination = mode;
  c.time_limit_s = 900.0;
  c.start_interval_s = 30.0;
  return c;
}

TEST(TeamExploration, SingleRobotExploresMostOfASmallBuilding) {
  const world::World w = small_world(3);
  const ExplorationResult r = run_team_exploration(w, team_config(1, Coordination::kNone), 1);
  EXPECT_GT(r.coverage, 0.9);
  EXPECT_GT(r.distance_m, 10.0);
  EXPECT_NEAR(r.score, r.explored_m2 / r.distance_m, 1e-9);
  EXPECT_EQ(r.robots.size(), 1u);
  EXPECT_DOUBLE_EQ(r.overlap, 0.0);
  EXPECT_TRUE(r.tags.empty()) << "no tags without rfid coordination";
}

TEST(TeamExploration, SameSeedSameResult) {
  const world::World w = small_world(4);
  const ExplorationResult a = run_team_exploration(w, team_config(2, Coordination::kRfid), 7);
  const ExplorationResult b = run_team_exploration(w, team_config(2, Coordination::kRfid), 7);
  EXPECT_EQ(a.distance_m, b.distance_m);
  EXPECT_EQ(a.explored_m2, b.explored_m2);
  EXPECT_EQ(a.tags.size(), b.tags.size());
}

}  // namespace
}  // namespace rfidslam::explore

namespace rfidslam::explore {
namespace {

TEST(TeamExploration, TwoRobotsWithTagsBeatTwoRobotsAlone) {
  // Fixed seeds chosen once (seed scan in docs/exploration.md); the difference must come from
  // the tags: the second robot read them and overlapped less.
  const world::World w = world::generate_floor_plan({.free_area_m2 = 150.0, .seed = 2});
  ExploreConfig c = team_config(2, Coordination::kNone);
  const ExplorationResult alone = run_team_exploration(w, c, 9);
  c.coordination = Coordination::kRfid;
  const ExplorationResult tags = run_team_exploration(w, c, 9);
  EXPECT_GT(tags.score, 1.2 * alone.score);
  EXPECT_LT(tags.overlap, alone.overlap);
  EXPECT_GT(tags.tag_traffic.transactions, tags.tags.size()) << "tags were read, not only dropped";
  EXPECT_GT(tags.robots[1].tag_reads, 0);
  EXPECT_GE(tags.coverage, c.coverage_target - 1e-9);
  EXPECT_GE(alone.coverage, c.coverage_target - 1e-9);
}

}  // namespace
}  // namespace rfidslam::explore
