// World: the simulated environment as a grid of materials (free, wall, glass, obstacle) with
// slip zones, victims, HF floor tags and UHF tags mounted on walls and shelves.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rfidslam/core/grid_map.hpp"
#include "rfidslam/core/ids.hpp"
#include "rfidslam/core/types.hpp"

namespace rfidslam::world {

/// What a cell is made of.
enum class Material : std::uint8_t {
  kFree = 0,      ///< drivable floor
  kWall = 1,      ///< opaque wall: stops laser and robot, attenuates UHF
  kGlass = 2,     ///< glass wall: stops the robot, the laser passes (reads max range)
  kObstacle = 3,  ///< low debris: stops the robot (it gets stuck), below the laser plane
  kShelf = 4,     ///< shelf: stops laser and robot, carries UHF tags
  kUnknown = 5,   ///< outside the known map (treated as wall)
};

/// A UHF tag mounted at a position with the normal of its face.
struct UhfTag {
  TagId id;
  Vec2 position = Vec2::Zero();
  double facing_rad = 0.0;
};

/// An HF tag lying on the floor before the run starts.
struct HfTag {
  TagId id;
  Vec2 position = Vec2::Zero();
};

struct Victim {
  std::uint32_t id = 0;
  Vec2 position = Vec2::Zero();
};

/// The world: materials, slip zones (cells where wheels slip), tags and victims.
struct World {
  std::string name;
  GridMap<Material> materials;
  GridMap<std::uint8_t> slip;  ///< 0 = normal ground, 1 = loose ground (newspaper, cardboard)
  std::vector<UhfTag> uhf_tags;
  std::vector<HfTag> hf_tags;
  std::vector<Victim> victims;
};

}  // namespace rfidslam::world
