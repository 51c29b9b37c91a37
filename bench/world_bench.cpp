// World-module benchmarks: ray casting (rays/s), wall crossings, queries, planning and floor-plan
// generation, each over world sizes 200 -> 20 000 m^2 of free area.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "rfidslam/world/generator.hpp"
#include "rfidslam/world/grid_planner.hpp"
#include "rfidslam/world/queries.hpp"
#include "rfidslam/world/ray_cast.hpp"

namespace {

using rfidslam::CellIndex;
using rfidslam::Vec2;
namespace w = rfidslam::world;

/// Generated worlds, one per area, made once per process.
const w::World& world_of(double area_m2) {
  static std::map<double, w::World> cache;
  auto it = cache.find(area_m2);
  if (it == cache.end()) {
    it = cache.emplace(area_m2, w::generate_floor_plan({.free_area_m2 = area_m2, .seed = 7})).first;
  }
  return it->second;
}

/// Random drivable points of a world.
std::vector<Vec2> free_points(const w::World& world, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const rfidslam::MapLimits& L = world.materials.limits();
  std::uniform_real_distribution<double> ux(0.0, L.width_m()), uy(0.0, L.height_m());
  std::vector<Vec2> points;
  while (points.size() < n) {
    const Vec2 p = L.origin_m() + Vec2(ux(rng), uy(rng));
    if (w::is_drivable(world, p)) points.push_back(p);
  }
  return points;
}

/// 4096 random angles (ray i uses angles[(i * 7) & 4095] from origins[i & 4095]).
std::vector<double> random_angles() {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> angle(-3.14159, 3.14159);
  std::vector<double> angles(4096);
  for (double& a : angles) a = angle(rng);
  return angles;
}

/// Laser-like rays: 4 m, random free origins and angles, in a generated building.
void BM_CastRay(benchmark::State& state) {
  const w::World& world = world_of(double(state.range(0)));
  const std::vector<Vec2> origins = free_points(world, 4096, 1);
  const std::vector<double> angles = random_angles();
  double mean_range = 0.0;
  for (std::size_t k = 0; k < 4096; ++k) {
    mean_range += w::cast_ray(world, origins[k], angles[(k * 7) & 4095], 4.0).range_m / 4096.0;
  }
  std::size_t i = 0;
  double sum = 0.0;
  for (auto _ : state) {
    sum += w::cast_ray(world, origins[i & 4095], angles[(i * 7) & 4095], 4.0).range_m;
    ++i;
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations());
  state.counters["mean_range_m"] = mean_range;
}
BENCHMARK(BM_CastRay)->Arg(200)->Arg(2000)->Arg(20000);

/// Brute-force peer of BM_CastRay on the same rays: march along the ray in steps of half a cell
/// (the naive ray caster of many simulators; it can still clip corners the DDA never misses).
void BM_CastRayMarching(benchmark::State& state) {
  const w::World& world = world_of(double(state.range(0)));
  const std::vector<Vec2> origins = free_points(world, 4096, 1);
  const std::vector<double> angles = random_angles();
  const rfidslam::MapLimits& L = world.materials.limits();
  const double step = 0.5 * L.resolution_m();
  std::size_t i = 0;
  double sum = 0.0;
  for (auto _ : state) {
    const Vec2 o = origins[i & 4095];
    const double a = angles[(i * 7) & 4095];
    const Vec2 d(std::cos(a), std::sin(a));
    double t = 0.0;
    for (; t < 4.0; t += step) {
      const auto m = world.materials.get(L.cell_of(o + t * d));
      if (!m || w::blocks_laser(*m)) break;
    }
    sum += std::min(t, 4.0);
    ++i;
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CastRayMarching)->Arg(200)->Arg(2000)->Arg(20000);

/// Worst case: every ray runs its full 4 m (80 cells at 0.05 m) through open space.
void BM_CastRayOpenSpace(benchmark::State& state) {
  w::World world;
  world.materials = rfidslam::GridMap<w::Material>(
      rfidslam::MapLimits(0.05, Vec2::Zero(), 400, 400), w::Material::kFree);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-3.14159, 3.14159);
  std::vector<double> angles(4096);
  for (double& a : angles) a = angle(rng);
  std::size_t i = 0;
  double sum = 0.0;
  for (auto _ : state) {
    sum += w::cast_ray(world, Vec2(10.0, 10.0), angles[i++ & 4095], 4.0).range_m;
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CastRayOpenSpace);

/// UHF attenuation: walls between a robot and a tag up to ~10 m away.
void BM_CountWallCrossings(benchmark::State& state) {
  const w::World& world = world_of(double(state.range(0)));
  const std::vector<Vec2> a = free_points(world, 4096, 4);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> offset(-7.0, 7.0);
  std::vector<Vec2> b;
  for (const Vec2& p : a) b.push_back(p + Vec2(offset(rng), offset(rng)));
  std::size_t i = 0;
  long total = 0;
  for (auto _ : state) {
    total += w::count_wall_crossings(world, a[i & 4095], b[i & 4095]);
    ++i;
  }
  benchmark::DoNotOptimize(total);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CountWallCrossings)->Arg(200)->Arg(20000);

void BM_GenerateFloorPlan(benchmark::State& state) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        w::generate_floor_plan({.free_area_m2 = double(state.range(0)), .seed = 7}));
  }
  state.counters["free_area_m2"] = double(state.range(0));
}
BENCHMARK(BM_GenerateFloorPlan)->Arg(200)->Arg(2000)->Arg(20000)->Unit(benchmark::kMillisecond);

void BM_ObstacleDistance(benchmark::State& state) {
  const w::World& world = world_of(double(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(w::obstacle_distance(world));
  state.counters["cells"] = double(world.materials.limits().cell_count());
}
BENCHMARK(BM_ObstacleDistance)->Arg(200)->Arg(2000)->Arg(20000)->Unit(benchmark::kMillisecond);

void BM_FreeArea(benchmark::State& state) {
  const w::World& world = world_of(double(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(w::free_area_m2(world));
}
BENCHMARK(BM_FreeArea)->Arg(200)->Arg(2000)->Arg(20000)->Unit(benchmark::kMillisecond);

/// A* between two far-apart drivable cells, and Dijkstra over the whole world.
void BM_PlanPath(benchmark::State& state) {
  const w::World& world = world_of(double(state.range(0)));
  const rfidslam::GridMap<float> cost = w::traversal_cost(world, {});
  const rfidslam::MapLimits& L = cost.limits();
  // The farthest apart pair of 64 random cells the robot fits in.
  std::vector<CellIndex> cells;
  for (const Vec2& p : free_points(world, 512, 8)) {
    if (std::isfinite(cost.at(L.cell_of(p))) && cells.size() < 64) cells.push_back(L.cell_of(p));
  }
  CellIndex start = cells.front(), goal = cells.front();
  for (const CellIndex& a : cells) {
    for (const CellIndex& b : cells) {
      if (std::hypot(a.x - b.x, a.y - b.y) > std::hypot(start.x - goal.x, start.y - goal.y)) {
        start = a;
        goal = b;
      }
    }
  }
  std::size_t length = 0;
  for (auto _ : state) {
    const auto path = w::plan_path(cost, start, goal);
    length = path ? path->size() : 0;
  }
  state.counters["path_cells"] = double(length);
}
BENCHMARK(BM_PlanPath)->Arg(200)->Arg(2000)->Arg(20000)->Unit(benchmark::kMillisecond);

void BM_TravelCostFrom(benchmark::State& state) {
  const w::World& world = world_of(double(state.range(0)));
  const rfidslam::GridMap<float> cost = w::traversal_cost(world, {});
  const CellIndex start = world.materials.limits().cell_of(free_points(world, 1, 9)[0]);
  for (auto _ : state) benchmark::DoNotOptimize(w::travel_cost_from(cost, start));
}
BENCHMARK(BM_TravelCostFrom)->Arg(200)->Arg(2000)->Arg(20000)->Unit(benchmark::kMillisecond);

}  // namespace
BENCHMARK_MAIN();
