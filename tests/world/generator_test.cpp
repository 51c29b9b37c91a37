// Generated floor plans: requested free area, connectivity, loops, determinism, shelves and
// tags (Vorst-like), placements, config validation.
#include "rfidslam/world/generator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/world/queries.hpp"

namespace rfidslam::world {
namespace {

/// One generated world per (area, shelves, seed), shared by the tests of this file.
const World& generated(double area, bool shelves, std::uint64_t seed) {
  static std::map<std::tuple<double, bool, std::uint64_t>, World> cache;
  auto key = std::make_tuple(area, shelves, seed);
  auto it = cache.find(key);
  if (it == cache.end()) {
    it = cache.emplace(key, generate_floor_plan({.free_area_m2 = area, .seed = seed,
                                                 .shelves = shelves})).first;
  }
  return it->second;
}

std::size_t count_material(const World& w, Material m) {
  return static_cast<std::size_t>(std::count(w.materials.data().begin(), w.materials.data().end(), m));
}

class FloorPlanArea : public ::testing::TestWithParam<double> {};

TEST_P(FloorPlanArea, HitsRequestedFreeAreaWithinFivePercent) {
  const double area = GetParam();
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const World& world = generated(area, area == 195.0, seed);
    const double got = free_area_m2(world);
    EXPECT_NEAR(got / area, 1.0, 0.05) << "area " << area << " seed " << seed << " got " << got;
  }
}

INSTANTIATE_TEST_SUITE_P(PaperWorlds, FloorPlanArea, ::testing::Values(263.0, 589.0, 1240.0, 195.0));

TEST(FloorPlan, FreeSpaceIsConnectedForTheRobot) {
  for (const auto& [area, shelves] : {std::pair{263.0, false}, {195.0, true}, {589.0, true}}) {
    const World& world = generated(area, shelves, 1);
    const double res = world.materials.limits().resolution_m();
    // Every free cell is in the largest component: no closed-off rooms.
    EXPECT_NEAR(free_area_m2(world), double(free_cell_count(world)) * res * res, 1e-9);
    // A robot of radius 0.25 m reaches at least 99 % of the cells it fits in.
    GridMap<float> clearance = obstacle_distance(world);
    World fits = world;
    for (std::size_t i = 0; i < clearance.data().size(); ++i) {
      fits.materials.data()[i] = clearance.data()[i] >= 0.25f ? Material::kFree : Material::kWall;
    }
    EXPECT_GT(free_area_m2(fits), 0.99 * double(free_cell_count(fits)) * res * res)
        << "area " << area;
  }
}

/// Non-free 4-connected islands of more than 1 m^2 that do not touch the grid border: each is
/// circled by free space, i.e. a loop a tour can close.
int enclosed_islands(const World& world) {
  const MapLimits& L = world.materials.limits();
  GridMap<std::uint8_t> solid(L, 0);
  for (std::size_t i = 0; i < solid.data().size(); ++i) {
    solid.data()[i] = world.materials.data()[i] != Material::kFree;
  }
  const Components parts = label_components(solid);
  std::vector<bool> touches(parts.sizes.size(), false);
  for (int x = 0; x < L.width(); ++x) {
    touches[parts.labels.at({x, 0})] = touches[parts.labels.at({x, L.height() - 1})] = true;
  }
  for (int y = 0; y < L.height(); ++y) {
    touches[parts.labels.at({0, y})] = touches[parts.labels.at({L.width() - 1, y})] = true;
  }
  int islands = 0;
  for (std::size_t k = 1; k < parts.sizes.size(); ++k) {
    const double area = double(parts.sizes[k]) * L.resolution_m() * L.resolution_m();
    islands += !touches[k] && area > 1.0;
  }
  return islands;
}

TEST(FloorPlan, HasCorridorLoops) {
  EXPECT_GE(enclosed_islands(generated(195.0, true, 1)), 1);
  EXPECT_GE(enclosed_islands(generated(1240.0, false, 1)), 4);
}

TEST(FloorPlan, SameSeedSameWorldOtherSeedOtherWorld) {
  const FloorPlanConfig config{.free_area_m2 = 150.0, .seed = 42, .shelves = true};
  const World a = generate_floor_plan(config);
  const World b = generate_floor_plan(config);
  EXPECT_EQ(a.materials.data(), b.materials.data());
  EXPECT_EQ(a.slip.data(), b.slip.data());
  ASSERT_EQ(a.uhf_tags.size(), b.uhf_tags.size());
  for (std::size_t i = 0; i < a.uhf_tags.size(); ++i) {
    EXPECT_EQ(a.uhf_tags[i].position, b.uhf_tags[i].position);
    EXPECT_EQ(a.uhf_tags[i].facing_rad, b.uhf_tags[i].facing_rad);
  }
  ASSERT_EQ(a.victims.size(), b.victims.size());
  const World c = generate_floor_plan({.free_area_m2 = 150.0, .seed = 43, .shelves = true});
  EXPECT_NE(a.materials.data(), c.materials.data());
}

TEST(FloorPlan, VorstLikeWorldHasShelvesAndFourHundredTags) {
  const World& world = generated(195.0, true, 1);
  EXPECT_GT(count_material(world, Material::kShelf), 0u);
  EXPECT_NEAR(double(world.uhf_tags.size()), 400.0, 25.0);
  const MapLimits& L = world.materials.limits();
  int on_shelf = 0;
  for (const UhfTag& tag : world.uhf_tags) {
    // The tag sits in a free cell and its back faces a wall or a shelf.
    ASSERT_TRUE(is_drivable(world, tag.position));
    const Vec2 back = tag.position - 0.03 * Vec2(std::cos(tag.facing_rad), std::sin(tag.facing_rad));
    const std::optional<Material> m = world.materials.get(L.cell_of(back));
    ASSERT_TRUE(m && (*m == Material::kWall || *m == Material::kShelf));
    on_shelf += *m == Material::kShelf;
  }
  EXPECT_GT(on_shelf, 40);
  for (std::size_t i = 0; i < world.uhf_tags.size(); ++i) {
    EXPECT_EQ(world.uhf_tags[i].id.value, i + 1);
  }
}

TEST(FloorPlan, CarriesGlassObstaclesSlipZonesAndVictims) {
  const World& world = generated(1240.0, false, 1);
  EXPECT_GT(count_material(world, Material::kGlass), 0u);
  EXPECT_GT(count_material(world, Material::kObstacle), 0u);
  EXPECT_EQ(count_material(world, Material::kShelf), 0u);
  const double slip = double(std::count(world.slip.data().begin(), world.slip.data().end(), 1));
  EXPECT_NEAR(slip / double(free_cell_count(world)), 0.04, 0.01);
  EXPECT_GE(world.victims.size(), 10u);
  const GridMap<float> clearance = obstacle_distance(world);
  for (const Victim& v : world.victims) {
    EXPECT_TRUE(is_drivable(world, v.position));
    EXPECT_GE(clearance.at(world.materials.limits().cell_of(v.position)), 0.4f - 1e-6f);
  }
  for (std::size_t i = 0; i < world.victims.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_GE((world.victims[i].position - world.victims[j].position).norm(), 3.0 - 1e-9);
    }
  }
}

TEST(FloorPlanConfig, ValidateNamesBadFields) {
  const auto message = [](const FloorPlanConfig& c) {
    try {
      c.validate();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message({}), "");
  EXPECT_NE(message({.free_area_m2 = 10.0}).find("free_area_m2"), std::string::npos);
  EXPECT_NE(message({.glass_share = 1.5}).find("glass_share"), std::string::npos);
  const std::string both = message({.corridor_width_m = 0.1, .door_width_m = 5.0});
  EXPECT_NE(both.find("corridor_width_m"), std::string::npos);
  EXPECT_NE(both.find("door_width_m"), std::string::npos);
  FloorPlanConfig bad_slip;
  bad_slip.placement.slip.area_share = -1.0;
  EXPECT_NE(message(bad_slip).find("area_share"), std::string::npos);
  EXPECT_THROW(generate_floor_plan({.resolution_m = 0.0}), ConfigError);
}

}  // namespace
}  // namespace rfidslam::world
