// Benchmarks of the explore module: a whole team run (reported per simulated robot-second),
// one target selection, and the tag codec.
#include <benchmark/benchmark.h>

#include <atomic>
#include <thread>
#include <vector>

#include "rfidslam/explore/fig3c.hpp"
#include "rfidslam/explore/tag_codec.hpp"

namespace rfidslam::explore {
namespace {

void BM_TeamRun(benchmark::State& state) {
  const world::World w = fig3c_world(static_cast<double>(state.range(0)));
  const int robots = static_cast<int>(state.range(1));
  const auto mode = static_cast<Coordination>(state.range(2));
  ExploreConfig config;
  config.robots = robots;
  config.coordination = mode;
  std::uint64_t seed = 1;
  double robot_seconds = 0.0;
  for (auto _ : state) {
    const ExplorationResult r = run_team_exploration(w, config, seed++);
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

// The Fig. 3c goal: 100 runs of 5 robots on the 1240 m^2 building (rfid, the slowest mode:
// it evaluates the utility of many more frontiers) on two threads, wall time.
void BM_Fig3cCell100Runs(benchmark::State& state) {
  const world::World w = fig3c_world(1240.0);
  ExploreConfig config;
  config.robots = 5;
  config.coordination = static_cast<Coordination>(state.range(0));
  constexpr int kRuns = 100;
  constexpr int kThreads = 2;
  double robot_seconds = 0.0;
  for (auto _ : state) {
    std::atomic<int> next{0};
    std::vector<double> per_thread(kThreads, 0.0);
    std::vector<std::thread> threads;
    for (int k = 0; k < kThreads; ++k) {
      threads.emplace_back([&, k] {
        for (int i = next++; i < kRuns; i = next++) {
          const ExplorationResult r = run_team_exploration(w, config, 1000 + i);
          for (const RobotTrack& t : r.robots) per_thread[k] += std::max(0.0, r.end_s - t.start_s);
        }
      });
    }
    for (std::thread& t : threads) t.join();
    for (const double s : per_thread) robot_seconds += s;
  }
  state.counters["robot_s"] = benchmark::Counter(robot_seconds, benchmark::Counter::kIsRate);
  // Wall seconds per simulated robot-second (both threads together).
  state.counters["s_per_robot_s"] = benchmark::Counter(
      robot_seconds, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Fig3cCell100Runs)
    ->Arg(static_cast<int>(Coordination::kRfid))
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

void BM_TagCodecRoundTrip(benchmark::State& state) {
  TagContent c;
  for (int i = 0; i < 60; ++i) c.visited.push_back({Vec2(0.07 * i - 2, 0.05 * i - 1), i * 3.0, RobotId{1}});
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
