// Scenario test on the simulator: the regression of session 1, where odometry + IMU tracked
// worse than raw odometry (tag_slam_pipeline_test's run: 120 m^2, high encoder noise). Cause:
// the robot pushed against obstacles for a quarter of the run (simulator as of 1c738ae); its
// wheels kept turning, and with the IMU's accurate heading this phantom travel added up along
// one direction instead of scattering as under raw odometry's wandering heading. With the
// slip detector (trained on other simulated drives) the EKF must beat raw odometry.
#include <gtest/gtest.h>

#include <cmath>

#include "rfidslam/core/random.hpp"
#include "rfidslam/sim/robot_config.hpp"
#include "rfidslam/sim/simulation.hpp"
#include "rfidslam/sim/tour.hpp"
#include "rfidslam/tracking/tracker.hpp"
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

}  // namespace
}  // namespace rfidslam::tracking
