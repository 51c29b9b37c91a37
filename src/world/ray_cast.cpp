// Amanatides & Woo (1987), "A Fast Voxel Traversal Algorithm for Ray Tracing": the ray steps
// from cell boundary to cell boundary, always crossing the nearer of the next x or y boundary.
#include "rfidslam/world/ray_cast.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rfidslam::world {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// One table lookup per cell instead of three comparisons.
template <bool (*Pred)(Material)>
constexpr std::array<bool, 256> make_table() {
  std::array<bool, 256> table{};
  for (int i = 0; i < 256; ++i) table[static_cast<std::size_t>(i)] = Pred(static_cast<Material>(i));
  return table;
}
constexpr std::array<bool, 256> kBlocksLaser = make_table<blocks_laser>();
constexpr std::array<bool, 256> kAttenuates = make_table<attenuates_uhf>();

/// DDA state in cell units: current cell, step direction, distance to the next boundaries.
struct Traversal {
  int ix = 0, iy = 0;
  int step_x = 0, step_y = 0;
  double t_max_x = kInf, t_max_y = kInf;
  double t_delta_x = kInf, t_delta_y = kInf;
};

Traversal start_traversal(const Vec2& g, const Vec2& dir) {
  Traversal s;
  s.ix = static_cast<int>(std::floor(g.x()));
  s.iy = static_cast<int>(std::floor(g.y()));
  if (dir.x() > 0.0) {
    s.step_x = 1;
    s.t_delta_x = 1.0 / dir.x();
    s.t_max_x = (s.ix + 1 - g.x()) * s.t_delta_x;
  } else if (dir.x() < 0.0) {
    s.step_x = -1;
    s.t_delta_x = -1.0 / dir.x();
    s.t_max_x = (g.x() - s.ix) * s.t_delta_x;
  }
  if (dir.y() > 0.0) {
    s.step_y = 1;
    s.t_delta_y = 1.0 / dir.y();
    s.t_max_y = (s.iy + 1 - g.y()) * s.t_delta_y;
  } else if (dir.y() < 0.0) {
    s.step_y = -1;
    s.t_delta_y = -1.0 / dir.y();
    s.t_max_y = (g.y() - s.iy) * s.t_delta_y;
  }
  return s;
}

/// Walks the cells along g + t * dir for t in [0, t_end] (cell units), calling
/// visit(material, t_enter) for each cell inside the grid until it returns true or the ray
/// leaves the grid. Returns the t at which it stopped, or +inf when it left the grid, or t_end.
template <typename Visit>
double traverse(const GridMap<Material>& grid, const Vec2& g, const Vec2& dir, double t_end,
                Visit&& visit) {
  const int w = grid.width();
  const int h = grid.height();
  // Test in doubles before converting: a far-away point does not fit an int.
  if (!(g.x() >= 0.0 && g.y() >= 0.0 && g.x() < w && g.y() < h)) return kInf;
  Traversal s = start_traversal(g, dir);
  if (s.ix >= w || s.iy >= h) return kInf;
  const Material* cells = grid.data().data();
  std::ptrdiff_t index = static_cast<std::ptrdiff_t>(s.iy) * w + s.ix;
  const std::ptrdiff_t row_step = static_cast<std::ptrdiff_t>(s.step_y) * w;
  if (visit(cells[index], 0.0)) return 0.0;
  if (s.step_x == 0 && s.step_y == 0) return t_end;  // no direction: the start cell only
  for (;;) {
    double t = 0.0;
    if (s.t_max_x < s.t_max_y) {
      t = s.t_max_x;
      if (t > t_end) return t_end;
      s.ix += s.step_x;
      if (static_cast<unsigned>(s.ix) >= static_cast<unsigned>(w)) return kInf;
      s.t_max_x += s.t_delta_x;
      index += s.step_x;
    } else {
      t = s.t_max_y;
      if (t > t_end) return t_end;
      s.iy += s.step_y;
      if (static_cast<unsigned>(s.iy) >= static_cast<unsigned>(h)) return kInf;
      s.t_max_y += s.t_delta_y;
      index += row_step;
    }
    if (visit(cells[index], t)) return t;
  }
}

/// Grid coordinates (cell units) of a world point.
Vec2 to_grid(const MapLimits& limits, const Vec2& p) {
  return (p - limits.origin_m()) / limits.resolution_m();
}

/// Clips segment a + s (b - a), s in [0, 1], to the box [0, w] x [0, h] (Liang-Barsky).
/// Returns false when the segment misses the box.
bool clip_to_box(const Vec2& a, const Vec2& d, double w, double h, double& s0, double& s1) {
  s0 = 0.0;
  s1 = 1.0;
  const std::array<double, 4> p = {-d.x(), d.x(), -d.y(), d.y()};
  const std::array<double, 4> q = {a.x(), w - a.x(), a.y(), h - a.y()};
  for (std::size_t i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0.0) {
      s0 = std::max(s0, r);
    } else {
      s1 = std::min(s1, r);
    }
  }
  return s0 <= s1;
}

}  // namespace

RayHit cast_ray(const World& world, const Vec2& origin, double angle_rad, double max_range_m) {
  if (!(max_range_m >= 0.0) || !std::isfinite(max_range_m)) {
    throw std::invalid_argument("cast_ray: max_range_m must be finite and >= 0");
  }
  if (!origin.allFinite() || !std::isfinite(angle_rad)) {
    throw std::invalid_argument("cast_ray: origin and angle must be finite");
  }
  const MapLimits& limits = world.materials.limits();
  const double res = limits.resolution_m();
  const Vec2 dir(std::cos(angle_rad), std::sin(angle_rad));
  Material hit_material = Material::kFree;
  const double t = traverse(world.materials, to_grid(limits, origin), dir, max_range_m / res,
                            [&hit_material](Material m, double) {
                              if (!kBlocksLaser[static_cast<std::uint8_t>(m)]) return false;
                              hit_material = m;
                              return true;
                            });
  if (t == kInf) return {max_range_m, false, Material::kUnknown};
  if (hit_material == Material::kFree) return {max_range_m, false, Material::kFree};
  return {std::min(t * res, max_range_m), true, hit_material};
}

int count_wall_crossings(const World& world, const Vec2& a, const Vec2& b) {
  if (!a.allFinite() || !b.allFinite()) {
    throw std::invalid_argument("count_wall_crossings: points must be finite");
  }
  const MapLimits& limits = world.materials.limits();
  const Vec2 ga = to_grid(limits, a);
  const Vec2 d = to_grid(limits, b) - ga;
  double s0 = 0.0;
  double s1 = 0.0;
  if (!clip_to_box(ga, d, limits.width(), limits.height(), s0, s1)) return 0;
  const double length = d.norm();
  if (!std::isfinite(length)) {
    throw std::invalid_argument("count_wall_crossings: points too far apart");
  }
  // Nudge the clipped start inside the box so that floor() lands on a valid cell.
  Vec2 start = ga + s0 * d;
  start.x() = std::clamp(start.x(), 0.0, std::nextafter(double(limits.width()), 0.0));
  start.y() = std::clamp(start.y(), 0.0, std::nextafter(double(limits.height()), 0.0));
  const Vec2 dir = length > 0.0 ? Vec2(d / length) : Vec2(1.0, 0.0);
  int crossings = 0;
  bool inside_wall = false;
  traverse(world.materials, start, dir, (s1 - s0) * length, [&](Material m, double) {
    const bool wall = kAttenuates[static_cast<std::uint8_t>(m)];
    if (wall && !inside_wall) ++crossings;
    inside_wall = wall;
    return false;
  });
  return crossings;
}

}  // namespace rfidslam::world
