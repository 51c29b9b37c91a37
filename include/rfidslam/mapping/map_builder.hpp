// Occupancy maps from a trajectory and laser scans: each scan is inserted at the pose the
// trajectory gives at its time (interpolated), e.g. to rebuild the map from a corrected
// trajectory after tag SLAM (Kleiner et al. 2006, Sec. IV).
#pragma once

#include <cstddef>
#include <vector>

#include "rfidslam/core/trajectory.hpp"
#include "rfidslam/mapping/occupancy_grid.hpp"

namespace rfidslam::mapping {

struct MapBuildConfig {
  double resolution_m = 0.05;
  double margin_m = 1.0;  ///< around the trajectory plus the laser's reach
  /// Beams are used up to this range (the grid covers trajectory + this) [m].
  double max_range_m = 4.0;
  std::size_t scan_stride = 1;  ///< insert every n-th scan (1 = all)
  OccupancyGridConfig grid;
  /// Throws ConfigError naming the bad fields.
  void validate() const;
};

/// Limits covering every pose of the trajectory plus max_range_m + margin_m.
MapLimits limits_around(const Trajectory& trajectory, const MapBuildConfig& config);

/// Inserts every scan (stride) whose time lies within the trajectory at the interpolated robot
/// pose times T_robot_laser. Scans outside the trajectory's time span are skipped and counted.
struct BuiltMap {
  OccupancyGrid grid;
  std::size_t scans_inserted = 0;
  std::size_t scans_skipped = 0;
};
BuiltMap build_map(const std::vector<LaserScan>& scans, const Trajectory& trajectory,
                   const Pose2& T_robot_laser, const MapBuildConfig& config);

/// The same into given limits (e.g. a team map covering every robot).
void insert_scans(const std::vector<LaserScan>& scans, const Trajectory& trajectory,
                  const Pose2& T_robot_laser, const MapBuildConfig& config, BuiltMap& map);

}  // namespace rfidslam::mapping
