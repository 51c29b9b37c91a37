#include "rfidslam/mapping/map_builder.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "rfidslam/core/errors.hpp"

namespace rfidslam::mapping {
namespace {

// The scan with beams beyond max_range_m shortened to read "no return" at max_range_m.
LaserScan clipped(const LaserScan& scan, double max_range_m) {
  if (scan.range_max_m <= max_range_m) return scan;
  LaserScan out = scan;
  out.range_max_m = max_range_m;
  for (float& r : out.ranges_m) {
    if (!(r < max_range_m)) r = static_cast<float>(max_range_m);
  }
  return out;
}

}  // namespace

void MapBuildConfig::validate() const {
  std::string errors;
  if (!(resolution_m > 0.0)) errors += " resolution_m must be positive;";
  if (!(margin_m >= 0.0)) errors += " margin_m must be non-negative;";
  if (!(max_range_m > 0.0)) errors += " max_range_m must be positive;";
  if (scan_stride == 0) errors += " scan_stride must be at least 1;";
  if (!errors.empty()) throw ConfigError("MapBuildConfig:" + errors);
  grid.validate();
}

MapLimits limits_around(const Trajectory& trajectory, const MapBuildConfig& config) {
  config.validate();
  if (trajectory.empty()) return MapLimits(config.resolution_m, Vec2::Zero(), 0, 0);
  Vec2 lo = trajectory.front().pose.translation();
  Vec2 hi = lo;
  for (const StampedPose& p : trajectory) {
    lo = lo.cwiseMin(p.pose.translation());
    hi = hi.cwiseMax(p.pose.translation());
  }
  const double pad = config.max_range_m + config.margin_m;
  lo -= Vec2::Constant(pad);
  hi += Vec2::Constant(pad);
  const Vec2 size = (hi - lo) / config.resolution_m;
  return MapLimits(config.resolution_m, lo, static_cast<int>(std::ceil(size.x())),
                   static_cast<int>(std::ceil(size.y())));
}

void insert_scans(const std::vector<LaserScan>& scans, const Trajectory& trajectory,
                  const Pose2& T_robot_laser, const MapBuildConfig& config, BuiltMap& map) {
  for (std::size_t i = 0; i < scans.size(); i += config.scan_stride) {
    const std::optional<Pose2> T_world_robot = interpolate(trajectory, scans[i].t_s);
    if (!T_world_robot) {
      ++map.scans_skipped;
      continue;
    }
    map.grid.insert_scan(*T_world_robot * T_robot_laser, clipped(scans[i], config.max_range_m));
    ++map.scans_inserted;
  }
}

BuiltMap build_map(const std::vector<LaserScan>& scans, const Trajectory& trajectory,
                   const Pose2& T_robot_laser, const MapBuildConfig& config) {
  BuiltMap map{OccupancyGrid(limits_around(trajectory, config), config.grid)};
  insert_scans(scans, trajectory, T_robot_laser, config, map);
  return map;
}

}  // namespace rfidslam::mapping
