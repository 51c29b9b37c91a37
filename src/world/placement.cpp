// Placement of tags, slip patches, obstacles and victims: random candidates from the seeded
// stream, accepted greedily under spacing rules (a dart-throwing Poisson-disk sampler with a
// bucket grid for the spacing test).
#include "rfidslam/world/placement.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/world/queries.hpp"

namespace rfidslam::world {
namespace {

/// Points accepted so far, bucketed on a square grid of side `spacing` for the spacing test.
class SpacedPoints {
 public:
  SpacedPoints(const MapLimits& limits, double spacing)
      : origin_(limits.origin_m()), cell_(std::max(spacing, 1e-3)) {
    nx_ = static_cast<int>(std::ceil(limits.width_m() / cell_)) + 1;
    ny_ = static_cast<int>(std::ceil(limits.height_m() / cell_)) + 1;
    buckets_.resize(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_));
  }

  /// True when no accepted point lies closer than `spacing` (+ the point's own extra).
  bool far_enough(const Vec2& p, double spacing) const {
    const int reach = static_cast<int>(std::ceil(spacing / cell_));
    const auto [bx, by] = bucket_of(p);
    for (int y = std::max(0, by - reach); y <= std::min(ny_ - 1, by + reach); ++y) {
      for (int x = std::max(0, bx - reach); x <= std::min(nx_ - 1, bx + reach); ++x) {
        for (const Vec2& q : buckets_[index(x, y)]) {
          if ((q - p).squaredNorm() < spacing * spacing) return false;
        }
      }
    }
    return true;
  }
  void add(const Vec2& p) {
    const auto [bx, by] = bucket_of(p);
    buckets_[index(bx, by)].push_back(p);
  }

 private:
  std::pair<int, int> bucket_of(const Vec2& p) const {
    const Vec2 g = (p - origin_) / cell_;
    return {std::clamp(static_cast<int>(std::floor(g.x())), 0, nx_ - 1),
            std::clamp(static_cast<int>(std::floor(g.y())), 0, ny_ - 1)};
  }
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(x);
  }
  Vec2 origin_;
  double cell_;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<Vec2>> buckets_;
};

/// Indices of the cells with mask != 0, shuffled, those with preferred != 0 first.
std::vector<std::size_t> shuffled_cells(const GridMap<std::uint8_t>& mask,
                                        const GridMap<std::uint8_t>* preferred, Rng& rng) {
  std::vector<std::size_t> first, second;
  for (std::size_t i = 0; i < mask.data().size(); ++i) {
    if (!mask.data()[i]) continue;
    (preferred && preferred->data()[i] ? first : second).push_back(i);
  }
  std::shuffle(first.begin(), first.end(), rng);
  std::shuffle(second.begin(), second.end(), rng);
  first.insert(first.end(), second.begin(), second.end());
  return first;
}

/// Draws `budget` cells at random (with replacement) from the mask cells with preferred != 0,
/// then `budget` from all mask cells, calling visit(cell) until it returns true (done). Cheaper
/// than shuffling millions of cells when only a few hundred are wanted.
template <typename Visit>
void draw_cells(const GridMap<std::uint8_t>& mask, const GridMap<std::uint8_t>* preferred,
                std::size_t budget, Rng& rng, Visit&& visit) {
  std::vector<std::size_t> first, all;
  for (std::size_t i = 0; i < mask.data().size(); ++i) {
    if (!mask.data()[i]) continue;
    all.push_back(i);
    if (preferred && preferred->data()[i]) first.push_back(i);
  }
  for (const std::vector<std::size_t>* cells : {&first, &all}) {
    if (cells->empty()) continue;
    std::uniform_int_distribution<std::size_t> pick(0, cells->size() - 1);
    for (std::size_t k = 0; k < budget; ++k) {
      if (visit((*cells)[pick(rng)])) return;
    }
  }
}

void check_zones(const World& world, const GridMap<std::uint8_t>* zones) {
  if (zones && zones->data().size() != world.materials.data().size()) {
    throw std::invalid_argument("placement: preferred mask must have the world's size");
  }
}

std::size_t scaled_count(double per_m2, double area_m2) {
  return static_cast<std::size_t>(std::llround(std::max(0.0, per_m2 * area_m2)));
}

constexpr std::array<std::array<int, 2>, 4> kNeighbours = {{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};

bool mounts_tags(Material m) { return m == Material::kWall || m == Material::kShelf; }

/// Every (free cell, wall direction) pair of the face cells of the free component mask.
std::vector<std::pair<Vec2, double>> tag_sites(const World& world, std::size_t cell,
                                               double offset_m) {
  const MapLimits& L = world.materials.limits();
  const CellIndex c = L.unlinear(cell);
  std::vector<std::pair<Vec2, double>> sites;
  for (const auto& [dx, dy] : kNeighbours) {
    const std::optional<Material> m = world.materials.get({c.x + dx, c.y + dy});
    if (!m || !mounts_tags(*m)) continue;
    const Vec2 to_wall(dx, dy);
    const Vec2 p = L.center_of(c) + to_wall * (0.5 * L.resolution_m() - offset_m);
    sites.emplace_back(p, std::atan2(-double(dy), -double(dx)));
  }
  return sites;
}

/// Area [m^2] of the cells with mask != 0.
double area_of(const GridMap<std::uint8_t>& mask) {
  const double res = mask.limits().resolution_m();
  return double(std::count(mask.data().begin(), mask.data().end(), 1)) * res * res;
}

/// Clears mask cells that have no wall or shelf 4-neighbour.
void keep_face_cells(const World& world, GridMap<std::uint8_t>& mask) {
  const MapLimits& L = world.materials.limits();
  for (std::size_t i = 0; i < mask.data().size(); ++i) {
    if (!mask.data()[i]) continue;
    const CellIndex c = L.unlinear(i);
    bool face = false;
    for (const auto& [dx, dy] : kNeighbours) {
      const std::optional<Material> m = world.materials.get({c.x + dx, c.y + dy});
      face = face || (m && mounts_tags(*m));
    }
    mask.data()[i] = face ? 1 : 0;
  }
}

}  // namespace

void UhfTagPlacement::validate() const {
  std::string bad;
  if (!(tags_per_m2 >= 0.0) || !std::isfinite(tags_per_m2)) bad += " tags_per_m2";
  if (!(min_spacing_m >= 0.0) || !std::isfinite(min_spacing_m)) bad += " min_spacing_m";
  if (!(wall_offset_m >= 0.0) || !std::isfinite(wall_offset_m)) bad += " wall_offset_m";
  if (!bad.empty()) throw ConfigError("uhf placement: must be finite and >= 0:" + bad);
}

void SlipZonePlacement::validate() const {
  std::string bad;
  if (!(area_share >= 0.0 && area_share <= 0.5)) bad += " area_share (in [0, 0.5])";
  if (!(patch_min_m > 0.0) || !std::isfinite(patch_min_m)) bad += " patch_min_m (> 0)";
  if (!(patch_max_m >= patch_min_m) || !std::isfinite(patch_max_m)) {
    bad += " patch_max_m (>= patch_min_m)";
  }
  if (!bad.empty()) throw ConfigError("slip placement: bad" + bad);
}

void ObstaclePlacement::validate() const {
  std::string bad;
  if (!(per_100m2 >= 0.0) || !std::isfinite(per_100m2)) bad += " per_100m2 (>= 0)";
  if (!(radius_min_m > 0.0) || !std::isfinite(radius_min_m)) bad += " radius_min_m (> 0)";
  if (!(radius_max_m >= radius_min_m) || !std::isfinite(radius_max_m)) {
    bad += " radius_max_m (>= radius_min_m)";
  }
  if (!(passage_m >= 0.0) || !std::isfinite(passage_m)) bad += " passage_m (>= 0)";
  if (!bad.empty()) throw ConfigError("obstacle placement: bad" + bad);
}

void VictimPlacement::validate() const {
  std::string bad;
  if (!(per_100m2 >= 0.0) || !std::isfinite(per_100m2)) bad += " per_100m2 (>= 0)";
  if (min_count < 0) bad += " min_count (>= 0)";
  if (!(clearance_m >= 0.0) || !std::isfinite(clearance_m)) bad += " clearance_m (>= 0)";
  if (!(min_spacing_m >= 0.0) || !std::isfinite(min_spacing_m)) bad += " min_spacing_m (>= 0)";
  if (!bad.empty()) throw ConfigError("victim placement: bad" + bad);
}

void PlacementConfig::validate() const {
  uhf.validate();
  slip.validate();
  obstacles.validate();
  victims.validate();
}

std::vector<UhfTag> place_uhf_tags(const World& world, const UhfTagPlacement& config, Rng& rng,
                                   const GridMap<std::uint8_t>* preferred) {
  config.validate();
  check_zones(world, preferred);
  GridMap<std::uint8_t> mask = largest_free_component(world);
  const std::size_t wanted = scaled_count(config.tags_per_m2, area_of(mask));
  keep_face_cells(world, mask);
  const double offset = std::min(config.wall_offset_m, 0.49 * world.materials.limits().resolution_m());
  SpacedPoints accepted(world.materials.limits(), config.min_spacing_m);
  std::vector<UhfTag> tags;
  for (const std::size_t cell : shuffled_cells(mask, preferred, rng)) {
    if (tags.size() >= wanted) break;
    for (const auto& [p, facing] : tag_sites(world, cell, offset)) {
      if (tags.size() >= wanted || !accepted.far_enough(p, config.min_spacing_m)) continue;
      accepted.add(p);
      tags.push_back({TagId{tags.size() + 1}, p, facing});
    }
  }
  return tags;
}

void place_slip_zones(World& world, const SlipZonePlacement& config, Rng& rng) {
  config.validate();
  const MapLimits& L = world.materials.limits();
  if (world.slip.data().size() != L.cell_count()) world.slip = GridMap<std::uint8_t>(L, 0);
  const GridMap<std::uint8_t> mask = largest_free_component(world);
  std::vector<std::size_t> cells;
  for (std::size_t i = 0; i < mask.data().size(); ++i) {
    if (mask.data()[i]) cells.push_back(i);
  }
  if (cells.empty()) return;
  const auto target = static_cast<std::size_t>(config.area_share * double(cells.size()));
  std::uniform_int_distribution<std::size_t> pick(0, cells.size() - 1);
  std::uniform_real_distribution<double> side(config.patch_min_m, config.patch_max_m);
  std::size_t covered = 0;
  for (int attempt = 0; covered < target && attempt < 100000; ++attempt) {
    const CellIndex c = L.unlinear(cells[pick(rng)]);
    const int half = static_cast<int>(std::lround(0.5 * side(rng) / L.resolution_m()));
    for (int y = c.y - half; y <= c.y + half; ++y) {
      for (int x = c.x - half; x <= c.x + half; ++x) {
        if (!L.contains({x, y}) || !mask.at({x, y}) || world.slip.at({x, y})) continue;
        world.slip.at({x, y}) = 1;
        ++covered;
      }
    }
  }
}

int place_obstacles(World& world, const ObstaclePlacement& config, Rng& rng) {
  config.validate();
  const MapLimits& L = world.materials.limits();
  const GridMap<float> clearance = obstacle_distance(world);
  const GridMap<std::uint8_t> mask = largest_free_component(world);
  const std::size_t wanted = scaled_count(config.per_100m2 / 100.0, area_of(mask));
  const double reach = 2.0 * config.radius_max_m + config.passage_m;
  SpacedPoints placed(L, reach);
  std::uniform_real_distribution<double> radius(config.radius_min_m, config.radius_max_m);
  // Only cells with room for the smallest disc are candidates.
  GridMap<std::uint8_t> candidates = mask;
  for (std::size_t i = 0; i < candidates.data().size(); ++i) {
    if (clearance.data()[i] < config.radius_min_m + config.passage_m) candidates.data()[i] = 0;
  }
  int count = 0;
  if (wanted == 0) return 0;
  draw_cells(candidates, nullptr, 50 * wanted + 100, rng, [&](std::size_t cell) {
    const double r = radius(rng);
    if (clearance.data()[cell] < r + config.passage_m) return false;
    const Vec2 centre = L.center_of(L.unlinear(cell));
    if (!placed.far_enough(centre, reach)) return false;
    placed.add(centre);
    const int span = static_cast<int>(std::ceil(r / L.resolution_m()));
    const CellIndex c = L.unlinear(cell);
    for (int y = c.y - span; y <= c.y + span; ++y) {
      for (int x = c.x - span; x <= c.x + span; ++x) {
        if (L.contains({x, y}) && (L.center_of({x, y}) - centre).norm() <= r) {
          world.materials.at({x, y}) = Material::kObstacle;
        }
      }
    }
    return static_cast<std::size_t>(++count) >= wanted;
  });
  return count;
}

std::vector<Victim> place_victims(const World& world, const VictimPlacement& config, Rng& rng,
                                  const GridMap<std::uint8_t>* preferred) {
  config.validate();
  check_zones(world, preferred);
  const MapLimits& L = world.materials.limits();
  const GridMap<float> clearance = obstacle_distance(world);
  GridMap<std::uint8_t> mask = largest_free_component(world);
  const std::size_t wanted = std::max(static_cast<std::size_t>(config.min_count),
                                      scaled_count(config.per_100m2 / 100.0, area_of(mask)));
  for (std::size_t i = 0; i < mask.data().size(); ++i) {
    if (clearance.data()[i] < config.clearance_m) mask.data()[i] = 0;
  }
  SpacedPoints placed(L, config.min_spacing_m);
  std::vector<Victim> victims;
  if (wanted == 0) return victims;
  draw_cells(mask, preferred, 50 * wanted + 100, rng, [&](std::size_t cell) {
    const Vec2 p = L.center_of(L.unlinear(cell));
    if (!placed.far_enough(p, config.min_spacing_m)) return false;
    placed.add(p);
    victims.push_back({static_cast<std::uint32_t>(victims.size() + 1), p});
    return victims.size() >= wanted;
  });
  return victims;
}

void populate_world(World& world, const PlacementConfig& config, std::uint64_t seed,
                    const GridMap<std::uint8_t>* tag_zones,
                    const GridMap<std::uint8_t>* victim_zones) {
  config.validate();
  check_zones(world, tag_zones);
  check_zones(world, victim_zones);
  if (world.slip.data().size() != world.materials.data().size()) {
    world.slip = GridMap<std::uint8_t>(world.materials.limits(), 0);
  }
  Rng obstacle_rng = make_rng(seed, "world.obstacles");
  place_obstacles(world, config.obstacles, obstacle_rng);
  Rng slip_rng = make_rng(seed, "world.slip");
  place_slip_zones(world, config.slip, slip_rng);
  Rng victim_rng = make_rng(seed, "world.victims");
  world.victims = place_victims(world, config.victims, victim_rng, victim_zones);
  Rng uhf_rng = make_rng(seed, "world.uhf");
  world.uhf_tags = place_uhf_tags(world, config.uhf, uhf_rng, tag_zones);
}

}  // namespace rfidslam::world
