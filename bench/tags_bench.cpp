// Benchmarks of RFID tag SLAM's correction (Kleiner et al. 2006; goal: < 10 ms on the 1240 m^2
// map, the paper took 9.87 s on a Pentium 4): one simulated Kleiner search run on the
// generated 1240 m^2 building (medium noise, tracked once with the EKF, the IMU and the slip
// detector, as in kleiner-fig3ab), then the whole correction repeated: tag graph, solve, tag
// marginals and the corrected trajectory (every tracked sample). The same-run peer is the
// non-linear variant (Levenberg-Marquardt on passage poses and tags) on the same passages.
#include <benchmark/benchmark.h>

#include <cmath>

#include "rfidslam/experiments/kleiner.hpp"
#include "rfidslam/experiments/tag_slam_pipeline.hpp"
#include "rfidslam/experiments/tracking_experiments.hpp"
#include "rfidslam/tags/tag_slam.hpp"

namespace rfidslam::tags {
namespace {

struct TrackedRun {
  std::vector<StampedPose> tracked;
  TagPassages passages;
  TagSlamConfig config;
};

// The 1240 m^2 run, simulated and tracked once (a few seconds).
const TrackedRun& run_1240() {
  static const TrackedRun run = [] {
    const experiments::KleinerScenario scenario{
        .area_m2 = 1240.0, .noise = sim::OdometryNoiseLevel::kMedium, .run_seed = 3};
    const Run simulated =
        experiments::simulate_kleiner_run(experiments::kleiner_world(scenario), scenario);
    experiments::TagSlamPipelineConfig config;
    config.tracker.use_scan_matching = false;
    const experiments::TagSlamPipelineResult r = experiments::track_runs(
        {simulated}, config, &experiments::kleiner_slip_models(scenario.noise).tree);
    TrackedRun out{r.robots.front().tracked, r.robots.front().track.tag_passages, {}};
    // The antenna as the pipeline takes it from the robot's description.
    const RobotDescription& robot = simulated.info.robot_description;
    out.config.graph.antenna_along_sigma_m = robot.hf_antenna_size_m.x() / std::sqrt(12.0);
    out.config.graph.antenna_across_sigma_m = robot.hf_antenna_size_m.y() / std::sqrt(12.0);
    out.config.graph.antenna_offset_m = robot.T_robot_hf_antenna.translation();
    return out;
  }();
  return run;
}

void correct(benchmark::State& state, Variant variant, bool marginals) {
  const TrackedRun& run = run_1240();
  TagSlamConfig config = run.config;
  config.variant = variant;
  config.tag_covariances = marginals;
  std::size_t tags = 0;
  std::size_t loops = 0;
  for (auto _ : state) {
    const TagSlamResult r = run_tag_slam(run.tracked, run.passages, config);
    if (!r.optimized) state.SkipWithError("the correction did not optimise");
    benchmark::DoNotOptimize(r.corrected.data());
    tags = r.tags.size();
    loops = r.graph.loop_closures;
  }
  state.counters["tags"] = static_cast<double>(tags);
  state.counters["passages"] = static_cast<double>(run.passages.size());
  state.counters["loops"] = static_cast<double>(loops);
  state.counters["samples"] = static_cast<double>(run.tracked.size());
}

void BM_CorrectionLinear1240(benchmark::State& state) { correct(state, Variant::kLinear, true); }
void BM_CorrectionLinearNoMarginals1240(benchmark::State& state) {
  correct(state, Variant::kLinear, false);
}
void BM_CorrectionNonlinear1240(benchmark::State& state) {
  correct(state, Variant::kNonlinear, true);
}
BENCHMARK(BM_CorrectionLinear1240)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CorrectionLinearNoMarginals1240)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CorrectionNonlinear1240)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rfidslam::tags

BENCHMARK_MAIN();
