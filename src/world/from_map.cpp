// Occupancy grid -> World: per-pixel classification, accumulation of pixel classes per world cell
// (one pass over the source), then the free-region filter.
#include "rfidslam/world/from_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/world/queries.hpp"

namespace rfidslam::world {
namespace {

enum PixelClass : std::uint8_t { kPixelFree = 0, kPixelOccupied = 1, kPixelUnknown = 2 };

PixelClass classify(std::int8_t value, const FromMapOptions& options) {
  if (value < 0) return kPixelUnknown;
  if (value >= options.occupied_min) return kPixelOccupied;
  if (value <= options.free_max) return kPixelFree;
  return kPixelUnknown;
}

Material from_counts(const std::array<std::uint32_t, 3>& n) {
  if (n[kPixelOccupied] > 0) return Material::kWall;
  const std::uint32_t total = n[kPixelFree] + n[kPixelUnknown];
  return 2 * n[kPixelFree] > total ? Material::kFree : Material::kUnknown;
}

/// Where the source pixels lie: origin and per-axis pixel size.
struct SourceGeometry {
  Vec2 origin;
  Vec2 pixel;
  int width, height;
  Vec2 centre(int u, int v) const {
    return origin + Vec2((u + 0.5) * pixel.x(), (v + 0.5) * pixel.y());
  }
};

GridMap<Material> resample(const GridMap<std::int8_t>& occupancy, const SourceGeometry& src,
                           const FromMapOptions& options) {
  const double res = options.resolution_m;
  const int w = std::max(1, static_cast<int>(std::ceil(src.width * src.pixel.x() / res - 1e-9)));
  const int h = std::max(1, static_cast<int>(std::ceil(src.height * src.pixel.y() / res - 1e-9)));
  const MapLimits limits(res, src.origin, w, h);
  std::vector<std::array<std::uint32_t, 3>> counts(limits.cell_count(), {0, 0, 0});
  for (int v = 0; v < src.height; ++v) {
    for (int u = 0; u < src.width; ++u) {
      const CellIndex c = limits.cell_of(src.centre(u, v));
      if (!limits.contains(c)) continue;
      ++counts[limits.linear(c)][classify(occupancy.at({u, v}), options)];
    }
  }
  GridMap<Material> materials(limits, Material::kUnknown);
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const auto& n = counts[i];
    if (n[0] + n[1] + n[2] > 0) {
      materials.data()[i] = from_counts(n);
      continue;
    }
    // Upsampling: the pixel under the cell centre.
    const Vec2 p = limits.center_of(limits.unlinear(i)) - src.origin;
    const int u = std::min(src.width - 1, static_cast<int>(std::floor(p.x() / src.pixel.x())));
    const int v = std::min(src.height - 1, static_cast<int>(std::floor(p.y() / src.pixel.y())));
    std::array<std::uint32_t, 3> one = {0, 0, 0};
    ++one[classify(occupancy.at({u, v}), options)];
    materials.data()[i] = from_counts(one);
  }
  return materials;
}

/// Free components that touch the grid border are marked as not kept.
void drop_border_components(const Components& parts, std::vector<bool>& keep) {
  const MapLimits& L = parts.labels.limits();
  for (int x = 0; x < L.width(); ++x) {
    keep[parts.labels.at({x, 0})] = keep[parts.labels.at({x, L.height() - 1})] = false;
  }
  for (int y = 0; y < L.height(); ++y) {
    keep[parts.labels.at({0, y})] = keep[parts.labels.at({L.width() - 1, y})] = false;
  }
}

void keep_free_region(GridMap<Material>& materials, FreeRegion region) {
  if (region == FreeRegion::kAll) return;
  GridMap<std::uint8_t> free(materials.limits(), 0);
  for (std::size_t i = 0; i < free.data().size(); ++i) {
    free.data()[i] = materials.data()[i] == Material::kFree;
  }
  const Components parts = label_components(free);
  std::vector<bool> candidate(parts.sizes.size(), true);
  candidate[0] = false;
  if (region == FreeRegion::kEnclosed) drop_border_components(parts, candidate);
  std::size_t best = 0;
  for (std::size_t k = 1; k < parts.sizes.size(); ++k) {
    if (candidate[k] && (best == 0 || parts.sizes[k] > parts.sizes[best])) best = k;
  }
  for (std::size_t i = 0; i < free.data().size(); ++i) {
    if (free.data()[i] && parts.labels.data()[i] != best) materials.data()[i] = Material::kUnknown;
  }
}

}  // namespace

void FromMapOptions::validate() const {
  std::string bad;
  if (!(resolution_m >= 0.005 && resolution_m <= 1.0)) bad += " resolution_m (in [0.005, 1])";
  if (occupied_min < 0 || occupied_min > 100) bad += " occupied_min (in [0, 100])";
  if (free_max < 0 || free_max >= occupied_min) bad += " free_max (in [0, occupied_min))";
  if (source_pixel_m && !(source_pixel_m->minCoeff() > 0.0 && source_pixel_m->allFinite())) {
    bad += " source_pixel_m (> 0)";
  }
  if (!bad.empty()) throw ConfigError("map options: bad" + bad);
}

World world_from_occupancy(const GridMap<std::int8_t>& occupancy, const FromMapOptions& options) {
  options.validate();
  if (occupancy.width() == 0 || occupancy.height() == 0) {
    throw std::invalid_argument("world_from_occupancy: empty occupancy grid");
  }
  const MapLimits& L = occupancy.limits();
  const SourceGeometry src{L.origin_m(),
                           options.source_pixel_m.value_or(Vec2::Constant(L.resolution_m())),
                           L.width(), L.height()};
  World world;
  world.materials = resample(occupancy, src, options);
  keep_free_region(world.materials, options.keep);
  world.slip = GridMap<std::uint8_t>(world.materials.limits(), 0);
  return world;
}

}  // namespace rfidslam::world
