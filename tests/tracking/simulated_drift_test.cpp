// Scenario test on the simulator: the regression of session 1, where odometry + IMU tracked
// worse than raw odometry (tag_slam_pipeline_test's run: 120 m^2, high encoder noise). Cause:
// the robot pushed against obstacles for a quarter of the run (simulator as of 1c738ae); its
// wheels kept turning, and with the IMU's accurate heading this phantom travel added up along
// one direction instead of scattering as under raw odometry's wandering heading. With the
// slip detector (trained on other simulated drives) the EKF must beat raw odometry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "rfidslam/core/random.hpp"
#include "rfidslam/experiments/tracking_experiments.hpp"
#include "rfidslam/sim/robot_config.hpp"
#include "rfidslam/sim/simulation.hpp"
#include "rfidslam/sim/tour.hpp"
#include "rfidslam/tracking/tracker.hpp"
#include "rfidslam/tracking/wheel_odometry.hpp"
#include "rfidslam/world/generator.hpp"

namespace rfidslam::tracking {
namespace {

// The Kleiner robot on a coverage tour of a generated building (as experiments::kleiner).
Run simulate(std::uint64_t world_seed, std::uint64_t run_seed, sim::OdometryNoiseLevel level,
             double tour_m) {
  world::FloorPlanConfig floor;
  floor.free_area_m2 = 120.0;
  floor.seed = world_seed;
  floor.placement.uhf.tags_per_m2 = 0.0;
  const world::World world = world::generate_floor_plan(floor);
  sim::RobotConfig robot = sim::robot_preset("kleiner");
  robot.encoders.noise = sim::odometry_noise(level);
  robot.dropper.T_robot_dropper = robot.hf.T_robot_antenna;
  const sim::CoverageConfig coverage{.covered_share = 0.8, .max_length_m = tour_m};
  const sim::TourPlanner planner(world, coverage.planner);
  Rng rng = make_rng(run_seed, "kleiner-start");
  const sim::Tour tour = planner.coverage_tour(coverage, planner.random_point(rng));
  sim::SimulationConfig config;
  config.seed = run_seed;
  return sim::simulate_robot(world, robot, tour.start, tour.waypoints, config);
}

struct Errors {
  double position_m = 0.0;
  double heading_rad = 0.0;
};

// Mean errors against truth without alignment (tracking starts at the true pose).
Errors mean_errors(const Run& run, const TrackResult& r, bool dead_reckoning) {
  Errors e;
  std::size_t j = 0;
  for (const TrackedPose& p : r.poses) {
    while (j + 1 < run.truth.size() && run.truth[j].t_s < p.t_s - 1e-9) ++j;
    const Pose2& x = dead_reckoning ? p.dead_reckoning : p.estimate.pose;
    e.position_m += (x.translation() - run.truth[j].pose.translation()).norm();
    e.heading_rad += std::abs(wrap_angle(x.yaw() - run.truth[j].pose.yaw()));
  }
  e.position_m /= static_cast<double>(r.poses.size());
  e.heading_rad /= static_cast<double>(r.poses.size());
  return e;
}

TEST(SimulatedDrift, ImuAndSlipDetectorBeatRawOdometryAtHighNoise) {
  std::vector<Dataset> training;
  for (std::uint64_t i = 0; i < 4; ++i) {
    training.push_back(
        slip_dataset(simulate(100 + i, 200 + i, sim::kOdometryNoiseLevels[i], 120.0), 0.2));
  }
  const SlipModel tree = train_slip_tree(training, {});
  const SlipModel threshold = train_slip_threshold(training, 0.2);
  const rfidslam::Run run = simulate(3, 4, sim::OdometryNoiseLevel::kHigh, 250.0);
  // The data has the property the test is about: wheels turning while the body does not
  // follow (slip zones, pushing against obstacles).
  double slip_s = 0.0;
  for (std::size_t i = 1; i < run.truth.size(); ++i) {
    if (run.truth[i].stuck || run.truth[i].slipping) slip_s += run.truth[i].t_s - run.truth[i - 1].t_s;
  }
  ASSERT_GT(slip_s, 0.02 * run.truth.back().t_s);
  TrackerConfig config{.use_scan_matching = false, .start_pose = run.truth.front().pose};
  const TrackResult plain = track(run, config);
  const Errors raw = mean_errors(run, plain, true);
  const Errors imu = mean_errors(run, plain, false);
  EXPECT_LT(imu.heading_rad, 0.2 * raw.heading_rad);
  for (const SlipModel* model : {&tree, &threshold}) {
    const TrackResult detected = track(run, config, model);
    const Errors e = mean_errors(run, detected, false);
    EXPECT_LT(e.position_m, 0.8 * raw.position_m)
        << (model == &tree ? "tree" : "threshold") << ": raw " << raw.position_m
        << " m, EKF without detector " << imu.position_m << " m";
    EXPECT_FALSE(detected.slips.empty());
  }
}

// The tracker's motion noise for a simulated robot (experiments::motion_noise_of) is what its
// encoders really do: over stretches of one keyframe distance (0.25 m of travel) without slip
// or pushing, the encoders' distance minus the body's true path length, divided by the
// predicted std, has an rms near 1 (measured 1.58 / 1.11 / 1.11 at low / medium / bad; the
// default 5 cm/sqrt(m) gives 0.05 / 0.10 / 0.92: far too loose below `bad`).
TEST(SimulatedDrift, TheRobotsMotionNoiseMatchesItsEncoders) {
  for (const sim::OdometryNoiseLevel level :
       {sim::OdometryNoiseLevel::kLow, sim::OdometryNoiseLevel::kMedium, sim::OdometryNoiseLevel::kBad}) {
    const rfidslam::Run run = simulate(11, 12, level, 60.0);
    sim::RobotConfig robot = sim::robot_preset("kleiner");
    robot.encoders.noise = sim::odometry_noise(level);
    const MotionNoise noise = experiments::motion_noise_of(robot, 0.25);
    // True path length at the truth's times, and whether the body was slipping or stuck.
    std::vector<double> path{0.0};
    for (std::size_t i = 1; i < run.truth.size(); ++i) {
      path.push_back(path.back() + (run.truth[i].pose.translation() - run.truth[i - 1].pose.translation()).norm());
    }
    const auto path_at = [&](double t) {
      const auto it = std::lower_bound(run.truth.begin(), run.truth.end(), t,
                                       [](const TruthState& s, double v) { return s.t_s < v; });
      const auto i = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(it - run.truth.begin(), 1, static_cast<std::ptrdiff_t>(run.truth.size()) - 1));
      const double f = std::clamp((t - run.truth[i - 1].t_s) / (run.truth[i].t_s - run.truth[i - 1].t_s), 0.0, 1.0);
      return path[i - 1] + f * (path[i] - path[i - 1]);
    };
    const auto disturbed = [&](double t0, double t1) {
      return std::any_of(run.truth.begin(), run.truth.end(), [&](const TruthState& s) {
        return s.t_s >= t0 - 0.1 && s.t_s <= t1 + 0.1 && (s.slipping || s.stuck);
      });
    };
    const std::vector<OdometryStep> steps = wheel_odometry_steps(run.wheel_ticks, run.info.robot_description);
    double sum_z2 = 0.0;
    double sum_default_z2 = 0.0;
    std::size_t n = 0;
    double d = 0.0;
    double t0 = steps.front().t0_s;
    for (const OdometryStep& s : steps) {
      d += s.d_m;
      if (std::abs(d) < 0.25) continue;
      if (!disturbed(t0, s.t1_s)) {
        const double e = std::abs(d) - (path_at(s.t1_s) - path_at(t0));
        sum_z2 += e * e / (noise.sigma_d_m_per_sqrt_m * noise.sigma_d_m_per_sqrt_m * std::abs(d));
        sum_default_z2 += e * e / (MotionNoise{}.sigma_d_m_per_sqrt_m * MotionNoise{}.sigma_d_m_per_sqrt_m * std::abs(d));
        ++n;
      }
      d = 0.0;
      t0 = s.t1_s;
    }
    ASSERT_GT(n, 50U);
    const double rms = std::sqrt(sum_z2 / static_cast<double>(n));
    const double rms_default = std::sqrt(sum_default_z2 / static_cast<double>(n));
    std::printf("%s: %zu stretches, normalised error rms %.2f (default noise %.3f)\n",
                std::string(sim::to_string(level)).c_str(), n, rms, rms_default);
    EXPECT_GT(rms, 0.5) << sim::to_string(level);
    EXPECT_LT(rms, 2.0) << sim::to_string(level);
  }
}

// The one choice of the trackers of simulated runs (rfidslam track, tracking-drift,
// kleiner-fig3ab's laser): the robot's motion noise at the config's own keyframe distance, over
// the config's other noise fields, and nothing else of the config changed.
TEST(SimulatedDrift, WithRobotMotionNoiseTakesTheConfigsKeyframeDistanceAndKeepsTheRest) {
  sim::RobotConfig robot = sim::robot_preset("kleiner");
  robot.encoders.noise = sim::odometry_noise(sim::OdometryNoiseLevel::kMedium);
  TrackerConfig config;
  config.scan_matcher.keyframe_distance_m = 1.0;
  config.motion.sigma_lateral_m_per_sqrt_m = 0.123;
  config.match_gate_chi2 = 7.5;
  const TrackerConfig out = experiments::with_robot_motion_noise(config, robot);
  const MotionNoise expected = experiments::motion_noise_of(robot, 1.0, config.motion);
  EXPECT_DOUBLE_EQ(out.motion.sigma_d_m_per_sqrt_m, expected.sigma_d_m_per_sqrt_m);
  EXPECT_DOUBLE_EQ(out.motion.sigma_imu_rad_per_sqrt_s, expected.sigma_imu_rad_per_sqrt_s);
  EXPECT_DOUBLE_EQ(out.motion.imu_yaw_white_rad, expected.imu_yaw_white_rad);
  // The keyframe distance enters the systematic part: 1 m gives another sigma than 0.25 m.
  EXPECT_GT(out.motion.sigma_d_m_per_sqrt_m,
            experiments::motion_noise_of(robot, 0.25).sigma_d_m_per_sqrt_m * 1.0001);
  EXPECT_LT(out.motion.sigma_d_m_per_sqrt_m, MotionNoise{}.sigma_d_m_per_sqrt_m);
  EXPECT_DOUBLE_EQ(out.motion.sigma_lateral_m_per_sqrt_m, 0.123);
  EXPECT_DOUBLE_EQ(out.match_gate_chi2, 7.5);
  EXPECT_DOUBLE_EQ(out.scan_matcher.keyframe_distance_m, 1.0);
}

}  // namespace
}  // namespace rfidslam::tracking
