// Generator of building floor plans for a requested free area and seed: rooms along a grid of
// corridor rings (loops), doors, glass walls, optional shelf halls (shop / store room), then
// obstacles, slip zones, victims and UHF tags placed by placement.hpp.
#pragma once

#include <cstdint>

#include "rfidslam/world/placement.hpp"
#include "rfidslam/world/world.hpp"

namespace rfidslam::world {

/// Parameters of a generated floor plan. Lengths in metres, shares in [0, 1].
struct FloorPlanConfig {
  double free_area_m2 = 263.0;  ///< requested free area (largest free component), hit within 5 %
  std::uint64_t seed = 1;       ///< same seed and config -> identical world
  bool shelves = false;         ///< shelf halls (shop / store room) in the inner blocks
  double resolution_m = 0.05;   ///< cell size
  double aspect_ratio = 1.3;    ///< building width / height
  double corridor_width_m = 1.8;      ///< mean corridor width (each corridor +-10 %)
  double room_depth_m = 4.0;          ///< mean depth of a row of rooms
  double room_width_min_m = 2.5;      ///< room width along its row, drawn in [min, max]
  double room_width_max_m = 5.0;
  double wall_thickness_m = 0.15;     ///< inner walls
  double outer_wall_thickness_m = 0.3;
  double door_width_m = 0.9;
  double inner_door_share = 0.3;  ///< chance of a door between neighbouring rooms (loops)
  double glass_share = 0.15;      ///< chance that a room's corridor wall is glass
  double shelf_hall_share = 0.5;  ///< with shelves: chance an inner block is a shelf hall (>= 1)
  double store_room_share = 0.4;  ///< with shelves: chance an outer room is a store room
  double shelf_depth_m = 0.5;
  double aisle_width_m = 1.3;
  PlacementConfig placement;  ///< obstacles, slip zones, victims, UHF tags
  /// Throws ConfigError naming every bad field.
  void validate() const;
};

/// A generated building: kWall everywhere but corridors, rooms and doors; kGlass corridor walls;
/// kShelf rows; obstacles, slip zones, victims, UHF tags along corridors and shelves first.
/// The free area (largest 4-connected free component) is within 5 % of config.free_area_m2.
World generate_floor_plan(const FloorPlanConfig& config);

}  // namespace rfidslam::world
