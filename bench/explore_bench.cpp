// Benchmarks of the explore module: a whole team run (reported per simulated robot-second),
// one target selection, and the tag codec.
#include <benchmark/benchmark.h>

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
