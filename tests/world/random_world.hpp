// Small random worlds for the world-module tests: random material cells over a small grid.
#pragma once

#include <random>

#include "rfidslam/world/world.hpp"

namespace rfidslam::world::testing {

/// A width x height world at resolution res_m with origin (ox, oy), each cell blocking with
/// probability p_block (walls, shelves, unknown) and glass/obstacle with small probability.
inline World random_world(std::mt19937_64& rng, int width, int height, double res_m,
                          double p_block, const Vec2& origin = Vec2(-1.3, 0.7)) {
  World world;
  world.materials = GridMap<Material>(MapLimits(res_m, origin, width, height), Material::kFree);
  world.slip = GridMap<std::uint8_t>(world.materials.limits(), 0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (Material& m : world.materials.data()) {
    const double r = u(rng);
    if (r < p_block * 0.6) {
      m = Material::kWall;
    } else if (r < p_block * 0.9) {
      m = Material::kShelf;
    } else if (r < p_block) {
      m = Material::kUnknown;
    } else if (r < p_block + 0.03) {
      m = Material::kGlass;
    } else if (r < p_block + 0.05) {
      m = Material::kObstacle;
    }
  }
  return world;
}

}  // namespace rfidslam::world::testing
