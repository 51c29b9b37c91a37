// FrontierTracker against a brute-force scan after every scan of random scenes.
#include "rfidslam/explore/frontiers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "test_support.hpp"

namespace rfidslam::explore {
namespace {

using mapping::CellState;
using mapping::OccupancyGrid;

std::set<std::pair<int, int>> as_set(const std::vector<CellIndex>& cells) {
  std::set<std::pair<int, int>> s;
  for (const CellIndex& c : cells) s.insert({c.x, c.y});
  return s;
}

LaserScan random_scan(std::mt19937_64& rng, int beams) {
  std::uniform_real_distribution<double> range(0.2, 5.0);
  LaserScan scan;
  scan.angle_min_rad = -2.0;
  scan.angle_increment_rad = 4.0 / beams;
  scan.range_max_m = 4.0;
  for (int i = 0; i < beams; ++i) scan.ranges_m.push_back(static_cast<float>(range(rng)));
  return scan;
}

TEST(FrontierTracker, MatchesBruteForceAfterEveryScan) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> pos(0.5, 7.5);
  std::uniform_real_distribution<double> yaw(-kPi, kPi);
  for (int world = 0; world < 5; ++world) {
    OccupancyGrid grid(MapLimits(0.2, Vec2::Zero(), 40, 40));
    FrontierTracker tracker(grid.limits());
    for (int scan = 0; scan < 30; ++scan) {
      const Pose2 pose(pos(rng), pos(rng), yaw(rng));
      const std::vector<CellIndex> changed = grid.insert_scan(pose, random_scan(rng, 60));
      tracker.update(grid, changed);
      const auto expected = as_set(find_frontiers_brute_force(grid));
      ASSERT_EQ(as_set(tracker.cells()), expected) << "world " << world << " scan " << scan;
      ASSERT_EQ(tracker.size(), expected.size());
    }
    EXPECT_GT(tracker.size(), 0u);
  }
}

TEST(FrontierTracker, RebuildEqualsIncremental) {
  std::mt19937_64 rng(6);
  OccupancyGrid grid(MapLimits(0.2, Vec2::Zero(), 30, 30));
  FrontierTracker incremental(grid.limits());
  for (int i = 0; i < 10; ++i) {
    incremental.update(grid, grid.insert_scan(Pose2(3.0, 3.0, i * 0.6), random_scan(rng, 40)));
  }
  FrontierTracker rebuilt;
  rebuilt.rebuild(grid);
  EXPECT_EQ(as_set(rebuilt.cells()), as_set(incremental.cells()));
}

TEST(IsFrontierCell, FreeCellNextToUnknownOnlyInsideTheGrid) {
  OccupancyGrid grid(MapLimits(1.0, Vec2::Zero(), 3, 1));
  grid.set_log_odds({0, 0}, -1.0f);  // free at the left edge
  grid.set_log_odds({1, 0}, -1.0f);  // free, right neighbour unknown
  EXPECT_FALSE(is_frontier_cell(grid, {0, 0})) << "outside the grid is not unknown";
  EXPECT_TRUE(is_frontier_cell(grid, {1, 0}));
  grid.set_log_odds({2, 0}, 2.0f);  // occupied
  EXPECT_FALSE(is_frontier_cell(grid, {1, 0}));
  EXPECT_FALSE(is_frontier_cell(grid, {2, 0})) << "occupied cells are never frontiers";
}

}  // namespace
}  // namespace rfidslam::explore
