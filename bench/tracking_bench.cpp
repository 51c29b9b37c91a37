// Benchmarks of pose tracking: one 682-beam scan through the scan matcher (match + map
// update), and a whole simulated 20-minute run through the tracker (odometry at 50 Hz, IMU,
// scans at 10 Hz, scan matching on). Worlds are a few walls with analytic ray casting.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "../tests/tracking/synthetic_world.hpp"  // walls and analytic ray casting
#include "rfidslam/tracking/tracker.hpp"

namespace rfidslam::tracking {
namespace {

using testing::cast;
using Wall = testing::Segment;

// A 6 x 4 m room with a block in it: what a 4 m Hokuyo sees from most places.
std::vector<Wall> room() { return testing::small_room(); }

LaserScan scan_at(const std::vector<Wall>& walls, const Pose2& pose, std::mt19937_64& rng) {
  LaserScan scan{.angle_min_rad = -deg_to_rad(120.0), .angle_increment_rad = deg_to_rad(240.0) / 681.0,
                 .range_max_m = 4.0};
  std::normal_distribution<double> noise(0.0, 0.01);
  for (int i = 0; i < 682; ++i) {
    const double r = cast(walls, pose.translation(), pose.yaw() + scan.angle_min_rad + i * scan.angle_increment_rad, 4.0);
    scan.ranges_m.push_back(static_cast<float>(r < 4.0 ? r + noise(rng) : r));
  }
  return scan;
}

// Truth along an elliptic loop around the block, 0.16-0.22 m/s: a pose at time t. The heading
// is the ellipse's tangent, as a skid-steered robot without side slip drives (until session 4
// it was a + pi/2, the tangent of a circle: the robot slid sideways by up to 9 deg, 3 cm per
// 0.25 m, which encoders cannot see, so the odometry gate rightly rejected 44 % of the matches).
Pose2 loop_pose(double t) {
  const double a = 0.12 * t;
  return {-0.5 + 1.8 * std::cos(a), 0.0 + 1.3 * std::sin(a), std::atan2(1.3 * std::cos(a), -1.8 * std::sin(a))};
}

void BM_ScanMatch682(benchmark::State& state) {
  const std::vector<Wall> walls = room();
  std::mt19937_64 rng(1);
  std::vector<LaserScan> scans;
  std::vector<Pose2> poses;
  for (int i = 0; i < 200; ++i) {
    poses.push_back(loop_pose(0.1 * i));
    scans.push_back(scan_at(walls, poses.back(), rng));
  }
  const ScanMatcherConfig config;
  std::size_t i = 0;
  std::size_t matched = 0;
  ScanMatcher matcher(config);
  for (auto _ : state) {
    const std::size_t k = i % scans.size();
    if (k == 0) matcher.clear();
    const ScanPoints points = scan_points(scans[k], Pose2(), config);
    const Pose2 guess = poses[k] * Pose2(0.03, -0.02, 0.01);  // odometry a few cm off
    const std::optional<ScanMatch> m = matcher.match(points.points, guess);
    matched += m ? 1 : 0;
    const Pose2 pose = m ? m->pose.pose : guess;
    if (matcher.wants_keyframe(pose)) matcher.insert(points.points, pose);
    benchmark::DoNotOptimize(m);
    ++i;
  }
  state.counters["scans_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["matched_share"] = static_cast<double>(matched) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ScanMatch682)->Unit(benchmark::kMicrosecond);

// A 20-minute run: 60 000 tick records, 12 000 scans of 682 beams.
Run twenty_minute_run() {
  Run run;
  run.info.robot_description.ticks_per_metre = 2000.0;
  run.info.robot_description.track_width_m = 0.4;
  const std::vector<Wall> walls = room();
  std::mt19937_64 rng(2);
  std::array<double, 4> travel{};
  const double dt = 0.02;
  Pose2 previous = loop_pose(0.0);
  for (int k = 0; k <= 60000; ++k) {
    const double t = k * dt;
    const Pose2 pose = loop_pose(t);
    const Pose2 step = previous.between(pose);
    const double d = step.x();
    const double turn = step.yaw() * 0.4 / 2.0;
    travel[0] += d - turn;
    travel[2] += d - turn;
    travel[1] += d + turn;
    travel[3] += d + turn;
    WheelTicks ticks{.t_s = t};
    for (std::size_t w = 0; w < 4; ++w) ticks.ticks[w] = std::llround(travel[w] * 1.02 * 2000.0);
    run.wheel_ticks.push_back(ticks);
    run.imu.push_back({t, pose.yaw(), 0.0});
    run.truth.push_back({t, pose, false, false});
    if (k % 5 == 0) {
      LaserScan s = scan_at(walls, pose, rng);
      s.t_s = t;
      run.scans.push_back(std::move(s));
    }
    previous = pose;
  }
  return run;
}

void BM_TrackTwentyMinuteRun(benchmark::State& state) {
  static const Run run = twenty_minute_run();
  TrackerConfig config;
  config.start_pose = run.truth.front().pose;
  std::size_t matched = 0;
  std::size_t gated = 0;
  double error_sum = 0.0;
  for (auto _ : state) {
    const TrackResult r = track(run, config);
    matched = r.count(ScanStatus::kMatched);
    gated = static_cast<std::size_t>(std::count_if(r.scans.begin(), r.scans.end(), [](const ScanLogEntry& e) { return e.gated; }));
    benchmark::DoNotOptimize(r);
    state.PauseTiming();
    // Mean position error against truth (scans are every 5th tick record).
    error_sum = 0.0;
    for (std::size_t i = 0; i < r.poses.size(); ++i) {
      error_sum += (r.poses[i].estimate.pose.translation() - run.truth[5 * i].pose.translation()).norm();
    }
    error_sum /= static_cast<double>(r.poses.size());
    state.ResumeTiming();
  }
  state.counters["scans"] = static_cast<double>(run.scans.size());
  state.counters["matched"] = static_cast<double>(matched);
  state.counters["gated"] = static_cast<double>(gated);
  state.counters["mean_error_m"] = error_sum;
}
BENCHMARK(BM_TrackTwentyMinuteRun)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace rfidslam::tracking

BENCHMARK_MAIN();
