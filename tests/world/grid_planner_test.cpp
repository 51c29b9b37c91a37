// Grid planner against Bellman-Ford on small random cost grids.
#include "rfidslam/world/grid_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace rfidslam::world {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

GridMap<float> random_costs(std::mt19937_64& rng, int w, int h, double p_blocked) {
  GridMap<float> cost(MapLimits(0.1, Vec2(-3.0, 4.0), w, h), 1.0f);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_real_distribution<float> c(1.0f, 5.0f);
  for (float& v : cost.data()) v = u(rng) < p_blocked ? std::numeric_limits<float>::infinity() : c(rng);
  return cost;
}

/// Bellman-Ford over every allowed step (path_cost_m of a two-cell path is the step cost).
std::vector<double> bellman_ford(const GridMap<float>& cost, CellIndex start) {
  const MapLimits& L = cost.limits();
  std::vector<double> d(L.cell_count(), kInf);
  if (!std::isfinite(cost.at(start))) return d;
  d[L.linear(start)] = 0.0;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (d[i] == kInf) continue;
      const CellIndex a = L.unlinear(i);
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const CellIndex b{a.x + dx, a.y + dy};
          if ((dx == 0 && dy == 0) || !L.contains(b)) continue;
          const double step = path_cost_m(cost, {a, b});
          if (d[i] + step < d[L.linear(b)] - 1e-12) {
            d[L.linear(b)] = d[i] + step;
            changed = true;
          }
        }
      }
    }
  }
  return d;
}

TEST(TravelCostFrom, MatchesBellmanFord) {
  std::mt19937_64 rng(17);
  for (int trial = 0; trial < 30; ++trial) {
    const GridMap<float> cost = random_costs(rng, 12, 9, 0.25);
    const CellIndex start{static_cast<int>(rng() % 12), static_cast<int>(rng() % 9)};
    const GridMap<float> got = travel_cost_from(cost, start);
    const std::vector<double> want = bellman_ford(cost, start);
    for (std::size_t i = 0; i < want.size(); ++i) {
      if (want[i] == kInf) {
        ASSERT_TRUE(std::isinf(got.data()[i]));
      } else {
        ASSERT_NEAR(got.data()[i], want[i], 1e-4 * (1.0 + want[i]));
      }
    }
  }
}

TEST(PlanPath, OptimalAgainstBellmanFord) {
  std::mt19937_64 rng(29);
  int found = 0, unreachable = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const GridMap<float> cost = random_costs(rng, 11, 10, 0.3);
    const CellIndex start{static_cast<int>(rng() % 11), static_cast<int>(rng() % 10)};
    const CellIndex goal{static_cast<int>(rng() % 11), static_cast<int>(rng() % 10)};
    const std::optional<std::vector<CellIndex>> path = plan_path(cost, start, goal);
    const double want = bellman_ford(cost, start)[cost.limits().linear(goal)];
    if (want == kInf) {
      EXPECT_FALSE(path.has_value());
      ++unreachable;
      continue;
    }
    ASSERT_TRUE(path.has_value());
    EXPECT_EQ(path->front(), start);
    EXPECT_EQ(path->back(), goal);
    EXPECT_NEAR(path_cost_m(cost, *path), want, 1e-9 * (1.0 + want));
    ++found;
  }
  EXPECT_GT(found, 30);
  EXPECT_GT(unreachable, 10);
}

TEST(PlanPath, NoCornerCuttingAndBadInput) {
  GridMap<float> cost(MapLimits(1.0, Vec2::Zero(), 2, 2), 1.0f);
  cost.at({1, 0}) = std::numeric_limits<float>::infinity();
  const auto path = plan_path(cost, {0, 0}, {1, 1});
  ASSERT_TRUE(path.has_value());
  EXPECT_EQ(path->size(), 3u);  // around the corner, not diagonally past the blocked cell
  EXPECT_DOUBLE_EQ(path_cost_m(cost, *path), 2.0);
  cost.at({0, 1}) = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(plan_path(cost, {0, 0}, {1, 1}).has_value());
  EXPECT_FALSE(plan_path(cost, {0, 0}, {5, 1}).has_value());
  cost.at({0, 1}) = std::nanf("");
  EXPECT_THROW(plan_path(cost, {0, 0}, {1, 1}), std::invalid_argument);
  EXPECT_THROW(travel_cost_from(cost, {0, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace rfidslam::world
