// Placement of UHF tags, slip zones, low obstacles and victims onto any World (generated or
// loaded from a map), each drawn from its own seeded stream.
#pragma once

#include <cstdint>
#include <vector>

#include "rfidslam/core/grid_map.hpp"
#include "rfidslam/core/random.hpp"
#include "rfidslam/world/world.hpp"

namespace rfidslam::world {

/// UHF tags mounted on wall and shelf faces that border the largest free component.
struct UhfTagPlacement {
  double tags_per_m2 = 2.05;   ///< tags per m^2 of free area (Vorst: ~400 tags in 195 m^2)
  double min_spacing_m = 0.2;  ///< minimum distance between two tags [m]
  double wall_offset_m = 0.01;  ///< distance of the tag in front of the face [m] (mount depth)
  void validate() const;
};

/// Patches of loose ground (newspaper, cardboard) where wheels slip.
struct SlipZonePlacement {
  double area_share = 0.04;  ///< share of the free area covered by slip patches [-]
  double patch_min_m = 0.5;  ///< side length of a patch, drawn uniformly in [min, max] [m]
  double patch_max_m = 2.0;
  void validate() const;
};

/// Low debris the robot gets stuck on (kObstacle: below the laser plane).
struct ObstaclePlacement {
  double per_100m2 = 1.0;      ///< obstacles per 100 m^2 of free area
  double radius_min_m = 0.1;   ///< disc radius, drawn uniformly in [min, max] [m]
  double radius_max_m = 0.25;
  double passage_m = 0.8;  ///< free gap kept around each obstacle (to walls and other obstacles)
  void validate() const;
};

/// Victims (points on drivable floor), spread out.
struct VictimPlacement {
  double per_100m2 = 1.0;     ///< victims per 100 m^2 of free area
  int min_count = 1;          ///< at least this many when there is room
  double clearance_m = 0.4;   ///< minimum distance to any non-free cell [m]
  double min_spacing_m = 3.0;  ///< minimum distance between victims [m]
  void validate() const;
};

/// Everything placed onto a world, in the order obstacles, slip zones, victims, UHF tags.
struct PlacementConfig {
  UhfTagPlacement uhf;
  SlipZonePlacement slip;
  ObstaclePlacement obstacles;
  VictimPlacement victims;
  void validate() const;
};

/// UHF tags on faces of kWall/kShelf cells next to the largest free component, facing into the
/// free cell, spaced at least min_spacing_m apart; cells with preferred != 0 (if given, same
/// limits as the world) are filled first. Ids 1..n. Fewer tags when the faces run out.
std::vector<UhfTag> place_uhf_tags(const World& world, const UhfTagPlacement& config, Rng& rng,
                                   const GridMap<std::uint8_t>* preferred = nullptr);

/// Marks square patches of free cells (largest component) as slip ground until area_share of
/// the free area is covered.
void place_slip_zones(World& world, const SlipZonePlacement& config, Rng& rng);

/// Turns discs of free cells into kObstacle where the disc keeps passage_m to every non-free
/// cell and to other obstacles, so the free space stays connected. Returns how many it placed.
int place_obstacles(World& world, const ObstaclePlacement& config, Rng& rng);

/// Victims on free cells with the clearance, spaced apart; preferred cells first.
std::vector<Victim> place_victims(const World& world, const VictimPlacement& config, Rng& rng,
                                  const GridMap<std::uint8_t>* preferred = nullptr);

/// Runs all placements with streams derived from seed ("world.obstacles", "world.slip",
/// "world.victims", "world.uhf"). Replaces the world's tags and victims; ensures world.slip
/// has the world's limits.
void populate_world(World& world, const PlacementConfig& config, std::uint64_t seed,
                    const GridMap<std::uint8_t>* tag_zones = nullptr,
                    const GridMap<std::uint8_t>* victim_zones = nullptr);

}  // namespace rfidslam::world
