#include "rfidslam/mapping/map_builder.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "rfidslam/core/errors.hpp"

namespace rfidslam::mapping {
namespace {

// A scan of a wall at x = wall_x seen from a robot at (x, 0) facing +x: beams over +-30 deg.
LaserScan wall_scan(double t, double x, double wall_x) {
  LaserScan s{t, -kPi / 6.0, kPi / 60.0, 4.0, {}};
  for (int i = 0; i <= 20; ++i) {
    const double a = s.angle_min_rad + i * s.angle_increment_rad;
    s.ranges_m.push_back(static_cast<float>((wall_x - x) / std::cos(a)));
  }
  return s;
}

TEST(MapBuilder, ScansLandWhereTheTrajectoryPutsThem) {
  Trajectory trajectory;
  std::vector<LaserScan> scans;
  for (int i = 0; i <= 10; ++i) {
    trajectory.push_back({double(i), Pose2(0.1 * i, 0.0, 0.0)});
    if (i < 10) scans.push_back(wall_scan(i + 0.5, 0.1 * i + 0.05, 3.0));  // between samples
  }
  scans.push_back(wall_scan(20.0, 1.0, 3.0));  // after the trajectory: skipped
  const BuiltMap map = build_map(scans, trajectory, Pose2(), {});
  EXPECT_EQ(map.scans_inserted, 10u);
  EXPECT_EQ(map.scans_skipped, 1u);
  const MapLimits& L = map.grid.limits();
  EXPECT_EQ(map.grid.state(L.cell_of(Vec2(3.01, 0.0))), CellState::kOccupied);
  EXPECT_EQ(map.grid.state(L.cell_of(Vec2(2.0, 0.0))), CellState::kFree);
  EXPECT_EQ(map.grid.state(L.cell_of(Vec2(3.5, 0.0))), CellState::kUnknown);
}

TEST(MapBuilder, ShiftedTrajectoryShiftsTheWall) {
  Trajectory trajectory{{0.0, Pose2(0.0, 1.0, 0.0)}, {1.0, Pose2(0.0, 1.0, 0.0)}};
  const BuiltMap map = build_map({wall_scan(0.5, 0.0, 2.0)}, trajectory, Pose2(), {});
  EXPECT_EQ(map.grid.state(map.grid.limits().cell_of(Vec2(2.01, 1.0))), CellState::kOccupied);
}

TEST(MapBuilder, InvalidConfigIsRejected) {
  MapBuildConfig config;
  config.scan_stride = 0;
  EXPECT_THROW(config.validate(), ConfigError);
}

}  // namespace
}  // namespace rfidslam::mapping
