// Small hand-made worlds for the sim tests: an empty walled room, with helpers to paint
// materials and slip zones into it.
#pragma once

#include "rfidslam/world/world.hpp"

namespace rfidslam::sim::testing {

/// A room of w x h metres of free floor inside a one-cell wall, origin at (0, 0) = the outer
/// corner; the free floor spans [res, w + res] x [res, h + res].
inline world::World make_room(double w, double h, double res = 0.05) {
  const int cw = static_cast<int>(std::lround(w / res)) + 2;
  const int ch = static_cast<int>(std::lround(h / res)) + 2;
  const MapLimits limits(res, Vec2(0, 0), cw, ch);
  world::World world;
  world.name = "test_room";
  world.materials = GridMap<world::Material>(limits, world::Material::kFree);
  world.slip = GridMap<std::uint8_t>(limits, 0);
  for (int x = 0; x < cw; ++x) {
    world.materials.at({x, 0}) = world::Material::kWall;
    world.materials.at({x, ch - 1}) = world::Material::kWall;
  }
  for (int y = 0; y < ch; ++y) {
    world.materials.at({0, y}) = world::Material::kWall;
    world.materials.at({cw - 1, y}) = world::Material::kWall;
  }
  return world;
}

/// Sets every cell whose centre lies in [lo, hi] to material m.
inline void paint(world::World& world, const Vec2& lo, const Vec2& hi, world::Material m) {
  const MapLimits& l = world.materials.limits();
  for (int y = 0; y < l.height(); ++y) {
    for (int x = 0; x < l.width(); ++x) {
      const Vec2 c = l.center_of({x, y});
      if (c.x() >= lo.x() && c.x() <= hi.x() && c.y() >= lo.y() && c.y() <= hi.y()) {
        world.materials.at({x, y}) = m;
      }
    }
  }
}

/// Marks every cell whose centre lies in [lo, hi] as loose ground.
inline void paint_slip(world::World& world, const Vec2& lo, const Vec2& hi) {
  const MapLimits& l = world.slip.limits();
  for (int y = 0; y < l.height(); ++y) {
    for (int x = 0; x < l.width(); ++x) {
      const Vec2 c = l.center_of({x, y});
      if (c.x() >= lo.x() && c.x() <= hi.x() && c.y() >= lo.y() && c.y() <= hi.y()) {
        world.slip.at({x, y}) = 1;
      }
    }
  }
}

}  // namespace rfidslam::sim::testing
