// Ray casting through a World's material grid (Amanatides-Woo DDA): laser range readings and
// counts of walls crossed by a segment (UHF attenuation).
#pragma once

#include "rfidslam/core/types.hpp"
#include "rfidslam/world/world.hpp"

namespace rfidslam::world {

/// Result of one cast ray.
struct RayHit {
  double range_m = 0.0;                 ///< distance to the hit, or max_range_m when nothing was hit
  bool hit = false;                     ///< false: max range reached (or left the grid into nothing)
  Material material = Material::kFree;  ///< material of the cell hit (kUnknown when leaving the grid)
};

/// True for materials that stop a laser beam: kWall, kShelf, kUnknown. kGlass and kObstacle
/// (below the scan plane) let the beam pass.
constexpr bool blocks_laser(Material m) {
  return m == Material::kWall || m == Material::kShelf || m == Material::kUnknown;
}

/// True for materials counted by count_wall_crossings: kWall and kShelf.
constexpr bool attenuates_uhf(Material m) {
  return m == Material::kWall || m == Material::kShelf;
}

/// Casts a ray from origin in direction angle_rad up to max_range_m. Laser semantics: kWall,
/// kShelf and kUnknown block (hit = true, range = distance to the cell's boundary, 0 when the
/// origin cell blocks); kGlass and kObstacle let the beam pass. A ray that leaves the grid
/// returns hit = false, range = max_range_m, material = kUnknown (nothing out there to reflect).
/// Throws std::invalid_argument for a negative or non-finite max range.
RayHit cast_ray(const World& world, const Vec2& origin, double angle_rad, double max_range_m);

/// Number of separate blocking runs (wall or shelf cells) the segment a-b crosses: for UHF
/// attenuation through walls. Cells outside the grid are not counted.
int count_wall_crossings(const World& world, const Vec2& a, const Vec2& b);

}  // namespace rfidslam::world
