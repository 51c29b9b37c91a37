// World queries against brute force: distance transform vs all-pairs minimum, components vs
// hand-built layouts, traversal cost vs its definition.
#include "rfidslam/world/queries.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "random_world.hpp"
#include "rfidslam/core/errors.hpp"

namespace rfidslam::world {
namespace {

World empty_world(int w, int h, double res) {
  World world;
  world.materials = GridMap<Material>(MapLimits(res, Vec2(2.0, -1.0), w, h), Material::kFree);
  world.slip = GridMap<std::uint8_t>(world.materials.limits(), 0);
  return world;
}

TEST(ObstacleDistance, MatchesBruteForceOnRandomWorlds) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const double p_block = trial == 0 ? 0.0 : 0.002 * trial;
    const World world = testing::random_world(rng, 23 + trial, 17, 0.05, p_block);
    const GridMap<float> dist = obstacle_distance(world);
    const MapLimits& L = world.materials.limits();
    for (int y = 0; y < L.height(); ++y) {
      for (int x = 0; x < L.width(); ++x) {
        double best = std::numeric_limits<double>::infinity();
        for (int v = 0; v < L.height(); ++v) {
          for (int u = 0; u < L.width(); ++u) {
            if (world.materials.at({u, v}) == Material::kFree) continue;
            best = std::min(best, std::hypot(u - x, v - y) * L.resolution_m());
          }
        }
        ASSERT_NEAR(dist.at({x, y}), best, 1e-5) << "trial " << trial << " at " << x << "," << y;
      }
    }
  }
}

TEST(FreeArea, LargestFourConnectedComponent) {
  World world = empty_world(10, 10, 0.5);
  for (int y = 0; y < 10; ++y) world.materials.at({4, y}) = Material::kWall;  // split 4 | 5
  EXPECT_NEAR(free_area_m2(world), 5 * 10 * 0.25, 1e-12);
  EXPECT_EQ(free_cell_count(world), 90u);
  world.materials.at({4, 3}) = Material::kFree;  // door joins both halves
  EXPECT_NEAR(free_area_m2(world), 91 * 0.25, 1e-12);
  // Diagonal contact does not connect.
  World checker = empty_world(2, 2, 1.0);
  checker.materials.at({0, 1}) = Material::kWall;
  checker.materials.at({1, 0}) = Material::kGlass;
  EXPECT_NEAR(free_area_m2(checker), 1.0, 1e-12);
  const GridMap<std::uint8_t> mask = largest_free_component(checker);
  EXPECT_EQ(mask.at({0, 0}), 1);
  EXPECT_EQ(mask.at({1, 1}), 0);
}

/// Flood-fill oracle: component label of every cell, numbered by first cell in row-major order.
std::vector<std::uint32_t> flood_labels(const GridMap<std::uint8_t>& mask) {
  const MapLimits& L = mask.limits();
  std::vector<std::uint32_t> labels(L.cell_count(), 0);
  std::uint32_t next = 0;
  for (std::size_t seed = 0; seed < labels.size(); ++seed) {
    if (!mask.data()[seed] || labels[seed]) continue;
    std::vector<CellIndex> stack = {L.unlinear(seed)};
    labels[seed] = ++next;
    while (!stack.empty()) {
      const CellIndex c = stack.back();
      stack.pop_back();
      for (const CellIndex n : {CellIndex{c.x + 1, c.y}, CellIndex{c.x - 1, c.y},
                                CellIndex{c.x, c.y + 1}, CellIndex{c.x, c.y - 1}}) {
        if (L.contains(n) && mask.at(n) && !labels[L.linear(n)]) {
          labels[L.linear(n)] = next;
          stack.push_back(n);
        }
      }
    }
  }
  return labels;
}

TEST(LabelComponents, MatchesFloodFill) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    GridMap<std::uint8_t> mask(MapLimits(0.1, Vec2::Zero(), 31, 17), 0);
    const double p = 0.3 + 0.01 * trial;  // around the percolation threshold: long snakes
    for (auto& m : mask.data()) m = u(rng) < p ? 1 : 0;
    const Components got = label_components(mask);
    const std::vector<std::uint32_t> want = flood_labels(mask);
    ASSERT_EQ(got.labels.data(), want);
    std::size_t total = 0;
    for (const std::size_t n : got.sizes) total += n;
    EXPECT_EQ(total, static_cast<std::size_t>(std::count(mask.data().begin(), mask.data().end(), 1)));
  }
}

TEST(IsDrivable, OnlyFreeCellsInsideTheGrid) {
  World world = empty_world(4, 4, 1.0);
  world.materials.at({1, 1}) = Material::kObstacle;
  EXPECT_TRUE(is_drivable(world, Vec2(2.5, -0.5)));
  EXPECT_FALSE(is_drivable(world, Vec2(3.5, 0.5)));
  EXPECT_FALSE(is_drivable(world, Vec2(1.9, 0.0)));
  EXPECT_FALSE(is_drivable(world, Vec2(6.1, 0.0)));
}

TEST(TraversalCost, BlocksNearWallsAndFadesOut) {
  World world = empty_world(40, 5, 0.05);
  for (int y = 0; y < 5; ++y) world.materials.at({0, y}) = Material::kWall;
  const TraversalCostConfig config{.robot_radius_m = 0.2, .comfort_m = 0.5, .near_wall_cost = 4.0};
  const GridMap<float> cost = traversal_cost(world, config);
  EXPECT_TRUE(std::isinf(cost.at({3, 2})));   // 0.15 m from the wall
  EXPECT_FLOAT_EQ(cost.at({4, 2}), 5.0f);     // exactly at the radius
  EXPECT_FLOAT_EQ(cost.at({9, 2}), 3.0f);     // halfway through the comfort band
  EXPECT_FLOAT_EQ(cost.at({30, 2}), 1.0f);
  EXPECT_THROW(traversal_cost(world, {.robot_radius_m = -1.0}), ConfigError);
}

}  // namespace
}  // namespace rfidslam::world
