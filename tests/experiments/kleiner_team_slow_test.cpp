// kleiner-team's columns on whole runs: a team whose robots share tags merges into one map with
// the groups' error equal to the team's; short tours share fewer tags, and when they share
// none the map splits, reported as groups with an error each instead of one team error.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "rfidslam/experiments/registry.hpp"

namespace rfidslam::experiments {
namespace {

std::map<std::string, double> team_values(const std::string& tour, std::uint64_t seed) {
  const RunSpec spec{.params = {{"map", "589"}, {"robots", "3"}, {"tour", tour}}, .seed = seed};
  return find_experiment("kleiner-team").run(spec);
}

TEST(KleinerTeam, AMergedTeamsGroupErrorIsItsTeamErrorAndShortToursShareFewerTags) {
  const std::map<std::string, double> cover = team_values("cover", 1);
  ASSERT_EQ(cover.at("groups"), 1.0) << "search tours shared out cover the building: one map";
  EXPECT_EQ(cover.at("merged"), 1.0);
  ASSERT_TRUE(std::isfinite(cover.at("team_error_m")));
  EXPECT_DOUBLE_EQ(cover.at("groups_error_m"), cover.at("team_error_m"));
  EXPECT_LT(cover.at("team_error_m"), 0.5);
  EXPECT_LT(team_values("100", 1).at("shared_tags"), cover.at("shared_tags") / 2.0);
}

TEST(KleinerTeam, ASplitMapReportsEachGroupsError) {
  bool split_seen = false;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const std::map<std::string, double> v = team_values("50", seed);
    if (v.at("groups") < 2.0) continue;
    split_seen = true;
    EXPECT_EQ(v.at("merged"), 0.0);
    EXPECT_TRUE(std::isnan(v.at("team_error_m"))) << "no one alignment for a split map";
    ASSERT_TRUE(std::isfinite(v.at("groups_error_m"))) << "each group has its own error";
    EXPECT_LT(v.at("groups_error_m"), 0.5);
    // Every group's tags are counted, and robots of different groups share none.
    EXPECT_GE(v.at("tags"), v.at("groups"));
    EXPECT_EQ(v.at("shared_tags") == 0.0, v.at("groups") == 3.0) << "3 robots, no tag shared";
  }
  EXPECT_TRUE(split_seen) << "50 m tours from random starts in 589 m^2 should split a map";
}

}  // namespace
}  // namespace rfidslam::experiments
