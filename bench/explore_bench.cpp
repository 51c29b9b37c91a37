// Benchmarks of the explore module: a whole team run (reported per simulated robot-second),
// one target selection, and the tag codec.
#include <benchmark/benchmark.h>

#include <atomic>
#include <ctime>
#include <thread>
#include <vector>

#include "rfidslam/explore/fig3c.hpp"
#include "rfidslam/explore/robot_explorer.hpp"
#include "rfidslam/explore/tag_codec.hpp"
#include "rfidslam/world/grid_planner.hpp"
#include "rfidslam/world/queries.hpp"
#include "rfidslam/world/ray_cast.hpp"

namespace rfidslam::explore {
namespace {

void BM_TeamRun(benchmark::State& state) {
  const world::World w = fig3c_world(static_cast<double>(state.range(0)));
  const int robots = static_cast<int>(state.range(1));
  const auto mode = static_cast<Coordination>(state.range(2));
  ExploreConfig config;
  config.robots = robots;
  config.coordination = mode;
  const ExplorationSite site = make_exploration_site(w, config);
  std::uint64_t seed = 1;
  double robot_seconds = 0.0;
  for (auto _ : state) {
    const ExplorationResult r = run_team_exploration(w, site, config, seed++);
    for (const RobotTrack& t : r.robots) robot_seconds += std::max(0.0, r.end_s - t.start_s);
    benchmark::DoNotOptimize(r.score);
  }
  // Seconds of CPU per simulated robot-second, as a rate: robot-seconds simulated per second.
  state.counters["robot_s"] = benchmark::Counter(robot_seconds, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TeamRun)
    ->Args({263, 5, static_cast<int>(Coordination::kRfid)})
    ->Args({1240, 5, static_cast<int>(Coordination::kNone)})
    ->Args({1240, 5, static_cast<int>(Coordination::kRfid)})
    ->Args({1240, 5, static_cast<int>(Coordination::kFull)})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

/// CPU time of the calling thread [s].
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The Fig. 3c goal: 100 runs of 5 robots on the 1240 m^2 building (rfid, the slowest mode:
// it evaluates the utility of many more frontiers) on two threads, wall time. The counters
// give each worker thread's CPU time (cpu0_s, cpu1_s) and their sum (cpu_s): on a loaded
// machine the wall time is the share of the cores the process got, the CPU time what the
// work costs (wall on two free cores ~ max(cpu0_s, cpu1_s)).
void BM_Fig3cCell100Runs(benchmark::State& state) {
  const world::World w = fig3c_world(1240.0);
  ExploreConfig config = fig3c_config();
  config.robots = 5;
  config.coordination = static_cast<Coordination>(state.range(0));
  const ExplorationSite site = make_exploration_site(w, config);
  constexpr int kRuns = 100;
  constexpr int kThreads = 2;
  double robot_seconds = 0.0;
  std::vector<double> cpu(kThreads, 0.0);
  for (auto _ : state) {
    std::atomic<int> next{0};
    std::vector<double> per_thread(kThreads, 0.0);
    std::vector<std::thread> threads;
    for (int k = 0; k < kThreads; ++k) {
      threads.emplace_back([&, k] {
        const double cpu_start = thread_cpu_s();
        for (int i = next++; i < kRuns; i = next++) {
          const ExplorationResult r = run_team_exploration(w, site, config, 1000 + i);
          for (const RobotTrack& t : r.robots) per_thread[k] += std::max(0.0, r.end_s - t.start_s);
        }
        cpu[k] += thread_cpu_s() - cpu_start;
      });
    }
    for (std::thread& t : threads) t.join();
    for (const double s : per_thread) robot_seconds += s;
  }
  state.counters["robot_s"] = benchmark::Counter(robot_seconds, benchmark::Counter::kIsRate);
  // Wall seconds per simulated robot-second (both threads together).
  state.counters["s_per_robot_s"] =
      benchmark::Counter(robot_seconds, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["cpu0_s"] = cpu[0];
  state.counters["cpu1_s"] = cpu[1];
  state.counters["cpu_s"] = cpu[0] + cpu[1];
  // CPU seconds per simulated robot-second (both threads' CPU over all robot-seconds).
  state.counters["cpu_s_per_robot_s"] =
      robot_seconds > 0.0 ? (cpu[0] + cpu[1]) / robot_seconds : 0.0;
}
BENCHMARK(BM_Fig3cCell100Runs)
    ->Arg(static_cast<int>(Coordination::kRfid))
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

/// A robot's map of the 1240 m^2 building after 360-degree scans from every 8th free cell of
/// its lower-left quarter (a mid-run state: frontiers along the quarter's edge), and a start.
struct MidRunMap {
  RobotExplorer explorer;
  Vec2 start;
};
MidRunMap mid_run_map() {
  const world::World w = fig3c_world(1240.0);
  const ExploreConfig config;
  const MapLimits& wl = w.materials.limits();
  const MapLimits limits(config.map_resolution_m, wl.origin_m() - Vec2(1.0, 1.0),
                         static_cast<int>((wl.width_m() + 2.0) / config.map_resolution_m),
                         static_cast<int>((wl.height_m() + 2.0) / config.map_resolution_m));
  MidRunMap m{RobotExplorer(RobotId{0}, limits, config), Vec2::Zero()};
  const GridMap<std::uint8_t> free = world::largest_free_component(w);
  bool have_start = false;
  for (int y = 0; y < wl.height() / 2; y += 8) {
    for (int x = 0; x < wl.width() / 2; x += 8) {
      if (free.at({x, y}) == 0) continue;
      const Vec2 p = wl.center_of({x, y});
      LaserScan scan;
      scan.angle_min_rad = -kPi;
      scan.angle_increment_rad = 2.0 * kPi / 180;
      scan.range_max_m = config.laser_range_m;
      for (int i = 0; i < 180; ++i) {
        const world::RayHit hit =
            world::cast_ray(w, p, -kPi + i * scan.angle_increment_rad, config.laser_range_m);
        scan.ranges_m.push_back(static_cast<float>(hit.hit ? hit.range_m : config.laser_range_m));
      }
      m.explorer.insert_scan(Pose2(p, 0.0), scan);
      if (!have_start) m.start = p;
      have_start = true;
    }
  }
  return m;
}

// Peer comparison: one target selection (early-stopped Dijkstra, Eq. 6) against the whole-grid
// Dijkstra of the world planner that session 1 ran (in a window, then on the whole grid).
void BM_SelectTarget(benchmark::State& state) {
  const MidRunMap m = mid_run_map();
  for (auto _ : state) benchmark::DoNotOptimize(m.explorer.select_target(m.start, 0.0));
  state.counters["frontiers"] = static_cast<double>(m.explorer.frontiers().size());
}
BENCHMARK(BM_SelectTarget)->Unit(benchmark::kMicrosecond);

void BM_WholeGridDijkstra(benchmark::State& state) {
  const MidRunMap m = mid_run_map();
  const CellIndex start = m.explorer.map().limits().cell_of(m.start);
  for (auto _ : state) {
    benchmark::DoNotOptimize(world::travel_cost_from(m.explorer.cost_grid(), start));
  }
}
BENCHMARK(BM_WholeGridDijkstra)->Unit(benchmark::kMicrosecond);

void BM_TagCodecRoundTrip(benchmark::State& state) {
  TagContent c;
  for (int i = 0; i < 60; ++i)
    c.visited.push_back({Vec2(0.07 * i - 2, 0.05 * i - 1), i * 3.0, RobotId{1}});
  for (int i = 0; i < 100; ++i) c.frontiers.push_back(Vec2(0.04 * i - 2, 1.0 - 0.03 * i));
  c.t_s = 200.0;
  const TagCodecConfig codec;
  for (auto _ : state) {
    const EncodeResult e = encode_tag(c, codec);
    benchmark::DoNotOptimize(decode_tag(e.bytes, codec));
  }
}
BENCHMARK(BM_TagCodecRoundTrip);

}  // namespace
}  // namespace rfidslam::explore

BENCHMARK_MAIN();
