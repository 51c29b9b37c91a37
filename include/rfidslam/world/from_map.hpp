// Worlds from occupancy maps (ROS map_server, HouseExpo renderings, Stage bitmaps): classify
// cells, resample to the world resolution, keep the reachable free region.
#pragma once

#include <cstdint>
#include <optional>

#include "rfidslam/core/grid_map.hpp"
#include "rfidslam/core/types.hpp"
#include "rfidslam/world/world.hpp"

namespace rfidslam::world {

/// Which free cells stay free; the others become kUnknown (unreachable, outside the map).
enum class FreeRegion : std::uint8_t {
  kAll,               ///< every free cell
  kLargestComponent,  ///< the largest 4-connected free component (one start cell reaches all)
  kEnclosed,          ///< the largest free component that does not touch the map border (Stage
                      ///< bitmaps, where white outside the building is free too)
};

struct FromMapOptions {
  double resolution_m = 0.05;  ///< cell size of the world [m]
  int occupied_min = 65;       ///< occupancy >= this is a wall (ROS occupied_thresh 0.65)
  int free_max = 19;           ///< 0 <= occupancy <= this is free (ROS free_thresh 0.196)
  FreeRegion keep = FreeRegion::kLargestComponent;
  /// Per-axis size of a source pixel [m] when the map is stretched (Stage bitmaps scaled to the
  /// world-file size per axis); default: the grid's own square resolution.
  std::optional<Vec2> source_pixel_m;
  void validate() const;  ///< throws ConfigError naming the bad fields
};

/// A World from an occupancy grid with ROS semantics (-1 unknown, 0..100 occupancy), resampled
/// to options.resolution_m over the same origin. A world cell takes the source pixels whose
/// centres fall inside it: any occupied pixel makes it kWall (thin walls survive downsampling),
/// otherwise a strict majority of free pixels makes it kFree, otherwise kUnknown; a cell without
/// a pixel centre (upsampling) takes the pixel under its own centre. No tags, no slip zones.
World world_from_occupancy(const GridMap<std::int8_t>& occupancy, const FromMapOptions& options);

}  // namespace rfidslam::world
