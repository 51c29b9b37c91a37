// Worlds from occupancy grids: classification, resampling (down and up), thin walls, free-region
// filters, options validation.
#include "rfidslam/world/from_map.hpp"

#include <gtest/gtest.h>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/world/queries.hpp"

namespace rfidslam::world {
namespace {

/// A w x h occupancy grid at res: unknown border of `pad` pixels, walls one pixel thick around
/// an inner free rectangle.
GridMap<std::int8_t> boxed_room(int w, int h, double res, int pad) {
  GridMap<std::int8_t> grid(MapLimits(res, Vec2(-1.0, 2.0), w, h), -1);
  for (int y = pad; y < h - pad; ++y) {
    for (int x = pad; x < w - pad; ++x) {
      const bool edge = x == pad || y == pad || x == w - pad - 1 || y == h - pad - 1;
      grid.at({x, y}) = edge ? 100 : 0;
    }
  }
  return grid;
}

TEST(WorldFromOccupancy, SameResolutionCopiesClasses) {
  GridMap<std::int8_t> grid = boxed_room(20, 10, 0.05, 2);
  grid.at({5, 5}) = 50;  // between the thresholds: unknown
  const World world = world_from_occupancy(grid, {.keep = FreeRegion::kAll});
  ASSERT_EQ(world.materials.width(), 20);
  EXPECT_EQ(world.materials.limits().origin_m(), Vec2(-1.0, 2.0));
  EXPECT_EQ(world.materials.at({0, 0}), Material::kUnknown);
  EXPECT_EQ(world.materials.at({2, 2}), Material::kWall);
  EXPECT_EQ(world.materials.at({4, 4}), Material::kFree);
  EXPECT_EQ(world.materials.at({5, 5}), Material::kUnknown);
  EXPECT_EQ(free_cell_count(world), std::size_t{14 * 4 - 1});
  EXPECT_EQ(world.slip.data().size(), world.materials.data().size());
}

TEST(WorldFromOccupancy, DownsamplingKeepsThinDiagonalWalls) {
  // 0.01 m pixels, a 1-pixel diagonal wall splitting a 4 m x 4 m room in two.
  GridMap<std::int8_t> grid = boxed_room(400, 400, 0.01, 0);
  for (int k = 1; k < 399; ++k) grid.at({k, k}) = 100;
  const World all = world_from_occupancy(grid, {.keep = FreeRegion::kAll});
  EXPECT_EQ(all.materials.width(), 80);
  EXPECT_DOUBLE_EQ(all.materials.limits().resolution_m(), 0.05);
  const double half = free_area_m2(all);
  EXPECT_NEAR(half, 8.0, 0.5);                                    // one of the two halves
  EXPECT_NEAR(double(free_cell_count(all)) * 0.0025, 16.0, 1.2);  // both halves
  const World largest = world_from_occupancy(grid, {});
  EXPECT_NEAR(double(free_cell_count(largest)) * 0.0025, half, 1e-9);
}

TEST(WorldFromOccupancy, UpsamplingKeepsArea) {
  const GridMap<std::int8_t> grid = boxed_room(30, 20, 0.1, 0);
  const World world = world_from_occupancy(grid, {.resolution_m = 0.05});
  EXPECT_EQ(world.materials.width(), 60);
  EXPECT_NEAR(free_area_m2(world), 28 * 18 * 0.01, 1e-9);
}

TEST(WorldFromOccupancy, StretchedPixels) {
  const GridMap<std::int8_t> grid = boxed_room(40, 40, 0.05, 0);
  const World world =
      world_from_occupancy(grid, {.source_pixel_m = Vec2(0.1, 0.05)});  // 4 m x 2 m
  EXPECT_EQ(world.materials.width(), 80);
  EXPECT_EQ(world.materials.height(), 40);
  EXPECT_NEAR(free_area_m2(world), 38 * 0.1 * 38 * 0.05, 0.2);
}

TEST(WorldFromOccupancy, EnclosedDropsOutsideWhite) {
  // A Stage-like bitmap: free everywhere, a walled building with 3 m x 2 m inside.
  GridMap<std::int8_t> grid(MapLimits(0.1, Vec2::Zero(), 60, 50), 0);
  for (int y = 10; y < 32; ++y) {
    for (int x = 10; x < 42; ++x) {
      const bool edge = x == 10 || y == 10 || x == 41 || y == 31;
      grid.at({x, y}) = edge ? 100 : 0;
    }
  }
  const World largest = world_from_occupancy(grid, {.resolution_m = 0.1});
  EXPECT_GT(free_area_m2(largest), 20.0);  // the outside is the largest component
  const World enclosed =
      world_from_occupancy(grid, {.resolution_m = 0.1, .keep = FreeRegion::kEnclosed});
  EXPECT_NEAR(free_area_m2(enclosed), 3.0 * 2.0, 1e-9);
  EXPECT_NEAR(double(free_cell_count(enclosed)) * 0.01, 6.0, 1e-9);
  EXPECT_EQ(enclosed.materials.at({0, 0}), Material::kUnknown);
}

TEST(FromMapOptions, ValidateNamesBadFields) {
  const GridMap<std::int8_t> grid = boxed_room(10, 10, 0.05, 0);
  EXPECT_THROW(world_from_occupancy(grid, {.resolution_m = 0.0}), ConfigError);
  try {
    FromMapOptions{.occupied_min = 10, .free_max = 20}.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("free_max"), std::string::npos);
  }
  EXPECT_THROW(world_from_occupancy(GridMap<std::int8_t>(), {}), std::invalid_argument);
}

}  // namespace
}  // namespace rfidslam::world
