// Tests of the log-odds occupancy grid: segment traversal against dense sampling, scan
// insertion in a square room, max-range clearing (never through a known wall), change lists
// against a full comparison.
#include "rfidslam/mapping/occupancy_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "rfidslam/core/errors.hpp"
#include "test_support.hpp"

namespace rfidslam::mapping {
namespace {

using rfidslam::testing::kTrials;

MapLimits room_limits() { return MapLimits(0.1, Vec2(-5.0, -5.0), 100, 100); }

std::set<std::pair<int, int>> as_set(const std::vector<CellIndex>& cells) {
  std::set<std::pair<int, int>> s;
  for (const CellIndex& c : cells) s.insert({c.x, c.y});
  return s;
}

/// Range from the origin to the walls of the square [-h, h]^2 in direction angle.
double range_to_square(const Vec2& origin, double angle, double h) {
  const Vec2 d(std::cos(angle), std::sin(angle));
  double t = 1e9;
  for (int axis = 0; axis < 2; ++axis) {
    if (std::abs(d[axis]) < 1e-12) continue;
    const double wall = d[axis] > 0 ? h : -h;
    t = std::min(t, (wall - origin[axis]) / d[axis]);
  }
  return t;
}

LaserScan square_room_scan(const Vec2& origin, double h, int beams, double range_max) {
  LaserScan scan;
  scan.angle_min_rad = -kPi;
  scan.angle_increment_rad = 2.0 * kPi / beams;
  scan.range_max_m = range_max;
  for (int i = 0; i < beams; ++i) {
    const double r = range_to_square(origin, scan.angle_min_rad + i * scan.angle_increment_rad, h);
    scan.ranges_m.push_back(static_cast<float>(std::min(r, range_max)));
  }
  return scan;
}

/// Beams along +x from the laser (all at angle 0), reading up to 4 m.
LaserScan beams_along_x(std::vector<float> ranges) {
  LaserScan scan;
  scan.angle_min_rad = 0.0;
  scan.angle_increment_rad = 0.0;
  scan.range_max_m = 4.0;
  scan.ranges_m = std::move(ranges);
  return scan;
}

TEST(CellsOnSegment, ContainsEveryDenselySampledCellAndIsFourConnected) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  const MapLimits limits = room_limits();
  for (int trial = 0; trial < kTrials; ++trial) {
    const Vec2 a(u(rng), u(rng));
    const Vec2 b(u(rng), u(rng));
    const std::vector<CellIndex> cells = cells_on_segment(limits, a, b);
    ASSERT_FALSE(cells.empty());
    EXPECT_EQ(cells.front(), limits.cell_of(a));
    EXPECT_EQ(cells.back(), limits.cell_of(b));
    for (std::size_t i = 1; i < cells.size(); ++i) {
      EXPECT_EQ(std::abs(cells[i].x - cells[i - 1].x) + std::abs(cells[i].y - cells[i - 1].y), 1);
    }
    const auto traversed = as_set(cells);
    EXPECT_EQ(traversed.size(), cells.size()) << "a cell visited twice";
    for (int k = 0; k <= 4000; ++k) {
      const Vec2 p = a + (b - a) * (k / 4000.0);
      const CellIndex c = limits.cell_of(p);
      // Samples within 1e-9 of a cell corner may fall either way; skip those.
      const Vec2 rel = (p - limits.origin_m()) / limits.resolution_m();
      if (std::abs(rel.x() - std::round(rel.x())) < 1e-7 ||
          std::abs(rel.y() - std::round(rel.y())) < 1e-7) {
        continue;
      }
      EXPECT_TRUE(traversed.count({c.x, c.y})) << "sample " << k << " missed";
    }
  }
}

TEST(OccupancyGrid, SquareRoomScanMarksWallsOccupiedAndInsideFree) {
  OccupancyGrid grid(room_limits());
  const Vec2 origin(0.3, -0.2);
  const std::vector<CellIndex> changed =
      grid.insert_scan(Pose2(origin, 0.0), square_room_scan(origin, 3.0, 720, 8.0));
  EXPECT_FALSE(changed.empty());
  EXPECT_EQ(grid.state(grid.limits().cell_of(origin)), CellState::kFree);
  EXPECT_EQ(grid.state(grid.limits().cell_of(Vec2(-2.0, 2.0))), CellState::kFree);
  // The wall cells just outside x = 3 (cells [3.0, 3.1)).
  for (double y = -2.5; y <= 2.5; y += 0.5) {
    EXPECT_EQ(grid.state(grid.limits().cell_of(Vec2(3.05, y))), CellState::kOccupied) << y;
    EXPECT_EQ(grid.state(grid.limits().cell_of(Vec2(3.5, y))), CellState::kUnknown) << y;
  }
  const GridMap<std::int8_t> ros = grid.to_ros();
  EXPECT_LT(ros.at(grid.limits().cell_of(origin)), 50);
  EXPECT_GT(ros.at(grid.limits().cell_of(Vec2(3.05, 0.0))), 50);
  EXPECT_EQ(ros.at(grid.limits().cell_of(Vec2(4.5, 4.5))), -1);
}

TEST(OccupancyGrid, MaxRangeBeamsClearUpToTheConfiguredDistanceWithoutHit) {
  OccupancyGrid grid(room_limits(), OccupancyGridConfig{.max_range_clear_m = 2.0});
  const LaserScan scan = beams_along_x({4.0f});
  grid.insert_scan(Pose2(0.0, 0.05, 0.0), scan);
  EXPECT_EQ(grid.state(grid.limits().cell_of(Vec2(1.95, 0.05))), CellState::kFree);
  EXPECT_EQ(grid.state(grid.limits().cell_of(Vec2(2.15, 0.05))), CellState::kUnknown);
  EXPECT_EQ(grid.count(CellState::kOccupied), 0u);

  OccupancyGrid ignoring(room_limits(), OccupancyGridConfig{.max_range_clear_m = 0.0});
  EXPECT_TRUE(ignoring.insert_scan(Pose2(0.0, 0.05, 0.0), scan).empty());
}

TEST(OccupancyGrid, AMaxRangeBeamDoesNotClearThroughAKnownWall) {
  OccupancyGrid grid(room_limits());
  const LaserScan wall_hit = beams_along_x({1.0f});  // a wall at x = 1
  const LaserScan no_return = beams_along_x({4.0f});  // the same beam drops out
  grid.insert_scan(Pose2(0.0, 0.05, 0.0), wall_hit);
  const CellIndex wall = grid.limits().cell_of(Vec2(1.05, 0.05));
  ASSERT_EQ(grid.state(wall), CellState::kOccupied);
  grid.insert_scan(Pose2(0.0, 0.05, 0.0), no_return);
  EXPECT_EQ(grid.state(grid.limits().cell_of(Vec2(0.55, 0.05))), CellState::kFree);
  EXPECT_EQ(grid.state(wall), CellState::kOccupied);
  EXPECT_FLOAT_EQ(grid.log_odds().at(wall), grid.config().log_odds_hit);
  EXPECT_EQ(grid.state(grid.limits().cell_of(Vec2(1.55, 0.05))), CellState::kUnknown)
      << "a free streak behind the wall";

  OccupancyGrid clearing(room_limits(), OccupancyGridConfig{.no_return_stops_at_occupied = false});
  clearing.insert_scan(Pose2(0.0, 0.05, 0.0), wall_hit);
  clearing.insert_scan(Pose2(0.0, 0.05, 0.0), no_return);
  EXPECT_EQ(clearing.state(clearing.limits().cell_of(Vec2(1.55, 0.05))), CellState::kFree);
}

TEST(OccupancyGrid, RepeatedHitsSaturateAndMissesCanClearAgain) {
  OccupancyGrid grid(room_limits());
  const CellIndex cell = grid.limits().cell_of(Vec2(1.05, 0.05));
  std::vector<CellIndex> changed;
  for (int i = 0; i < 20; ++i) grid.insert_ray(Vec2(0.05, 0.05), Vec2(1.05, 0.05), true, changed);
  EXPECT_FLOAT_EQ(grid.log_odds().at(cell), grid.config().log_odds_max);
  int passes = 0;
  while (grid.state(cell) != CellState::kFree && passes < 100) {
    grid.insert_ray(Vec2(0.05, 0.05), Vec2(2.05, 0.05), false, changed);
    ++passes;
  }
  EXPECT_EQ(grid.state(cell), CellState::kFree);
  EXPECT_GT(passes, 5);  // the clamp keeps it from flipping after one miss
}

TEST(OccupancyGrid, ChangedCellsEqualAFullComparisonOfStates) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-2.5, 2.5);
  std::uniform_real_distribution<double> yaw(-kPi, kPi);
  OccupancyGrid grid(room_limits());
  for (int trial = 0; trial < 40; ++trial) {
    const Vec2 origin(pos(rng), pos(rng));
    LaserScan scan = square_room_scan(origin, 3.0, 90, 2.5);
    scan.angle_min_rad += yaw(rng);  // a rotated, partly wrong scan: cells flip both ways
    std::vector<CellState> before;
    for (std::size_t i = 0; i < grid.limits().cell_count(); ++i) {
      before.push_back(grid.state(grid.limits().unlinear(i)));
    }
    const auto changed = as_set(grid.insert_scan(Pose2(origin, 0.0), scan));
    std::set<std::pair<int, int>> expected;
    for (std::size_t i = 0; i < grid.limits().cell_count(); ++i) {
      const CellIndex c = grid.limits().unlinear(i);
      if (grid.state(c) != before[i]) expected.insert({c.x, c.y});
    }
    ASSERT_EQ(changed, expected) << "trial " << trial;
  }
}

TEST(OccupancyGrid, HitWinsOverMissInTheSameScan) {
  OccupancyGrid grid(room_limits());
  // Same direction: the second beam passes the first one's end.
  grid.insert_scan(Pose2(0.0, 0.05, 0.0), beams_along_x({1.0f, 3.0f}));
  EXPECT_EQ(grid.state(grid.limits().cell_of(Vec2(1.0 + 1e-3, 0.05))), CellState::kOccupied);
}

TEST(OccupancyGridConfig, ValidateNamesBadFields) {
  try {
    OccupancyGridConfig{.log_odds_hit = -1.0f, .free_threshold = 0.5f}.validate();
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("log_odds_hit"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("free_threshold"), std::string::npos);
  }
  EXPECT_NO_THROW(OccupancyGridConfig{}.validate());
}

}  // namespace
}  // namespace rfidslam::mapping
