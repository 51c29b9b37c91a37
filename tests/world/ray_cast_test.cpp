// Ray casting against two brute-force oracles: exact slab intersection with every blocking
// cell, and fine-step marching.
#include "rfidslam/world/ray_cast.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "random_world.hpp"
#include "rfidslam/core/angle.hpp"

namespace rfidslam::world {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Entry distance of the ray into the axis-aligned box [lo, hi], or +inf if it misses.
double slab_entry(const Vec2& o, const Vec2& d, const Vec2& lo, const Vec2& hi) {
  double t0 = 0.0;
  double t1 = kInf;
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (o[k] < lo[k] || o[k] >= hi[k]) return kInf;
      continue;
    }
    double a = (lo[k] - o[k]) / d[k];
    double b = (hi[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t0 <= t1 ? t0 : kInf;
}

/// Exact oracle: nearest blocking cell by slab test over all cells; leaving the grid = miss.
RayHit slab_oracle(const World& world, const Vec2& o, double angle, double max_range) {
  const MapLimits& L = world.materials.limits();
  const Vec2 d(std::cos(angle), std::sin(angle));
  double best = kInf;
  Material material = Material::kFree;
  for (int y = 0; y < L.height(); ++y) {
    for (int x = 0; x < L.width(); ++x) {
      const Material m = world.materials.at({x, y});
      if (!blocks_laser(m)) continue;
      const Vec2 lo = L.origin_m() + L.resolution_m() * Vec2(x, y);
      const double t = slab_entry(o, d, lo, lo + Vec2::Constant(L.resolution_m()));
      if (t < best) {
        best = t;
        material = m;
      }
    }
  }
  const Vec2 grid_hi = L.origin_m() + Vec2(L.width_m(), L.height_m());
  // Exit distance of the ray from the grid box.
  double exit = kInf;
  for (int k = 0; k < 2; ++k) {
    if (d[k] > 0) exit = std::min(exit, (grid_hi[k] - o[k]) / d[k]);
    if (d[k] < 0) exit = std::min(exit, (L.origin_m()[k] - o[k]) / d[k]);
  }
  if (best <= max_range && best < exit) return {best, true, material};
  if (exit <= max_range) return {max_range, false, Material::kUnknown};
  return {max_range, false, Material::kFree};
}

Vec2 random_point_in(std::mt19937_64& rng, const MapLimits& L) {
  std::uniform_real_distribution<double> ux(0.0, L.width_m());
  std::uniform_real_distribution<double> uy(0.0, L.height_m());
  return L.origin_m() + Vec2(ux(rng), uy(rng));
}

TEST(CastRay, MatchesSlabOracleOnRandomWorlds) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> range(0.0, 3.0);
  int hits = 0, misses = 0, leaves = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const World world = testing::random_world(rng, 30, 24, 0.05 * (1 + trial % 3), 0.04);
    for (int r = 0; r < 50; ++r) {
      const Vec2 o = random_point_in(rng, world.materials.limits());
      const double a = angle(rng);
      const double max_range = range(rng);
      const RayHit got = cast_ray(world, o, a, max_range);
      const RayHit want = slab_oracle(world, o, a, max_range);
      ASSERT_EQ(got.hit, want.hit) << "trial " << trial << " ray " << r;
      ASSERT_NEAR(got.range_m, want.range_m, 1e-9);
      ASSERT_EQ(got.material, want.material);
      (want.hit ? hits : want.material == Material::kUnknown ? leaves : misses)++;
    }
  }
  // The random worlds exercise every outcome.
  EXPECT_GT(hits, 300);
  EXPECT_GT(misses, 50);
  EXPECT_GT(leaves, 50);
}

TEST(CastRay, MatchesFineMarchingOracle) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  int corner_clips = 0, rays = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const World world = testing::random_world(rng, 40, 40, 0.05, 0.03);
    const MapLimits& L = world.materials.limits();
    for (int r = 0; r < 30; ++r) {
      const Vec2 o = random_point_in(rng, L);
      const double a = angle(rng);
      const Vec2 d(std::cos(a), std::sin(a));
      const double step = 1e-4;
      double t = 0.0;
      bool left_grid = false;
      for (; t < 4.0; t += step) {
        const auto m = world.materials.get(L.cell_of(o + t * d));
        left_grid = !m.has_value();
        if (!m || blocks_laser(*m)) break;
      }
      const RayHit got = cast_ray(world, o, a, 4.0);
      if (left_grid) {
        EXPECT_FALSE(got.hit);
        EXPECT_EQ(got.range_m, 4.0);
        continue;
      }
      // DDA never misses a cell: it stops no later than the marcher, and at most one step
      // earlier except when the ray clips a cell corner shorter than the step.
      EXPECT_LE(got.range_m, std::min(t, 4.0) + 1e-9);
      if (got.range_m < std::min(t, 4.0) - step - 1e-9) ++corner_clips;
      ++rays;
    }
  }
  EXPECT_LE(corner_clips, rays / 100);
}

TEST(CastRay, GlassAndObstaclesLetTheBeamPass) {
  World world;
  world.materials = GridMap<Material>(MapLimits(0.1, Vec2::Zero(), 20, 3), Material::kFree);
  world.materials.at({5, 1}) = Material::kGlass;
  world.materials.at({8, 1}) = Material::kObstacle;
  world.materials.at({12, 1}) = Material::kShelf;
  const RayHit hit = cast_ray(world, Vec2(0.05, 0.15), 0.0, 4.0);
  EXPECT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, 1.15, 1e-12);
  EXPECT_EQ(hit.material, Material::kShelf);
  const RayHit short_ray = cast_ray(world, Vec2(0.05, 0.15), 0.0, 1.0);
  EXPECT_FALSE(short_ray.hit);
  EXPECT_EQ(short_ray.range_m, 1.0);
  const RayHit inside = cast_ray(world, Vec2(1.25, 0.15), 2.0, 4.0);
  EXPECT_TRUE(inside.hit);
  EXPECT_EQ(inside.range_m, 0.0);
  EXPECT_THROW(cast_ray(world, Vec2(0.05, 0.15), 0.0, -1.0), std::invalid_argument);
  EXPECT_THROW(cast_ray(world, Vec2(0.05, 0.15), std::nan(""), 1.0), std::invalid_argument);
  EXPECT_THROW(count_wall_crossings(world, Vec2(std::nan(""), 0.0), Vec2::Zero()),
               std::invalid_argument);
  // Far outside the grid: nothing there, no overflow.
  const RayHit far = cast_ray(world, Vec2(1e300, -1e300), 1.0, 4.0);
  EXPECT_FALSE(far.hit);
  EXPECT_EQ(far.material, Material::kUnknown);
  EXPECT_EQ(count_wall_crossings(world, Vec2(1e300, 0.15), Vec2(2e300, 0.15)), 0);
}

/// Brute force: sample the segment densely and count rising edges into wall/shelf cells.
int marched_crossings(const World& world, const Vec2& a, const Vec2& b) {
  const MapLimits& L = world.materials.limits();
  const int n = 20000;
  int count = 0;
  bool inside = false;
  for (int k = 0; k <= n; ++k) {
    const Vec2 p = a + (b - a) * (double(k) / n);
    const auto m = world.materials.get(L.cell_of(p));
    const bool wall = m && attenuates_uhf(*m);
    if (wall && !inside) ++count;
    inside = wall;
  }
  return count;
}

TEST(CountWallCrossings, MatchesMarchingOnRandomWorlds) {
  std::mt19937_64 rng(23);
  int mismatches = 0, total = 0, nonzero = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const World world = testing::random_world(rng, 30, 30, 0.1, 0.08);
    // Segments may start or end outside the grid.
    MapLimits wider(0.1, world.materials.limits().origin_m() - Vec2(1.0, 1.0), 50, 50);
    for (int r = 0; r < 20; ++r) {
      const Vec2 a = random_point_in(rng, wider);
      const Vec2 b = random_point_in(rng, wider);
      const int got = count_wall_crossings(world, a, b);
      const int want = marched_crossings(world, a, b);
      // Marching can skip a corner clipped by less than its step, so allow rare differences.
      if (got != want) ++mismatches;
      EXPECT_GE(got, want);
      nonzero += want > 0;
      ++total;
    }
  }
  EXPECT_LE(mismatches, total / 50);
  EXPECT_GT(nonzero, total / 2);
}

TEST(CountWallCrossings, CountsSeparateWalls) {
  World world;
  world.materials = GridMap<Material>(MapLimits(0.1, Vec2::Zero(), 30, 3), Material::kFree);
  for (int x : {5, 6, 7, 15, 20}) world.materials.at({x, 1}) = Material::kWall;
  world.materials.at({10, 1}) = Material::kGlass;
  world.materials.at({21, 1}) = Material::kShelf;
  EXPECT_EQ(count_wall_crossings(world, Vec2(0.05, 0.15), Vec2(2.95, 0.15)), 3);
  EXPECT_EQ(count_wall_crossings(world, Vec2(2.95, 0.15), Vec2(0.05, 0.15)), 3);
  EXPECT_EQ(count_wall_crossings(world, Vec2(0.05, 0.15), Vec2(0.45, 0.15)), 0);
  EXPECT_EQ(count_wall_crossings(world, Vec2(0.65, 0.15), Vec2(0.65, 0.15)), 1);
  EXPECT_EQ(count_wall_crossings(world, Vec2(-5.0, 0.15), Vec2(10.0, 0.15)), 3);
}

}  // namespace
}  // namespace rfidslam::world
