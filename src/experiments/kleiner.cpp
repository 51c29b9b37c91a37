#include "rfidslam/experiments/kleiner.hpp"

#include <string>

#include "rfidslam/core/random.hpp"
#include "rfidslam/sim/robot_config.hpp"
#include "rfidslam/sim/simulation.hpp"
#include "rfidslam/sim/tour.hpp"
#include "rfidslam/world/generator.hpp"

namespace rfidslam::experiments {

world::World kleiner_world(const KleinerScenario& scenario) {
  world::FloorPlanConfig config;
  config.free_area_m2 = scenario.area_m2;
  config.seed = scenario.world_seed;
  config.placement.uhf.tags_per_m2 = 0.0;  // HF tags only: the robot drops them
  if (!scenario.slip_zones) config.placement.slip.area_share = 0.0;
  return world::generate_floor_plan(config);
}

sim::RobotConfig kleiner_robot(const KleinerScenario& scenario) {
  sim::RobotConfig robot = sim::robot_preset("kleiner");
  robot.encoders.noise = sim::odometry_noise(scenario.noise);
  if (scenario.dropper) robot.dropper = *scenario.dropper;
  // The tag falls under the reader's antenna, so the drop itself is the tag's first passage
  // (the tag's position is then known from the pose at the drop, as in Kleiner's robot).
  robot.dropper.T_robot_dropper = robot.hf.T_robot_antenna;
  return robot;
}

sim::TagDropperConfig dense_dropper() {
  sim::TagDropperConfig d = sim::robot_preset("kleiner").dropper;
  d.density_radius_m = 1.5;  // preset 2.5
  d.base_p = 0.4;             // preset 0.12
  return d;
}

namespace {

sim::Tour search_tour(const world::World& world, const KleinerScenario& scenario,
                      double max_length_m, const std::string& stream) {
  const sim::CoverageConfig coverage{.covered_share = scenario.covered_share,
                                     .max_length_m = max_length_m};
  const sim::TourPlanner planner(world, coverage.planner);
  Rng rng = make_rng(scenario.run_seed, stream);
  const Vec2 start = planner.random_point(rng);
  return planner.coverage_tour(coverage, start);
}

}  // namespace

Run simulate_kleiner_run(const world::World& world, const KleinerScenario& scenario) {
  sim::Tour tour = search_tour(world, scenario, scenario.max_tour_m, "kleiner-start");
  if (scenario.return_to_start && !tour.waypoints.empty()) {
    std::vector<Vec2> back(tour.waypoints.rbegin() + 1, tour.waypoints.rend());
    back.push_back(tour.start.translation());
    tour.waypoints.insert(tour.waypoints.end(), back.begin(), back.end());
  }
  sim::SimulationConfig config;
  config.seed = scenario.run_seed;
  return sim::simulate_robot(world, kleiner_robot(scenario), tour.start, tour.waypoints, config);
}

std::vector<Run> simulate_kleiner_team(const world::World& world, const KleinerScenario& scenario,
                                       std::size_t robots, double start_interval_s) {
  sim::SimulationConfig config;
  config.seed = scenario.run_seed;
  sim::Simulation simulation(world, config);
  for (std::size_t k = 0; k < robots; ++k) {
    const sim::Tour tour = search_tour(world, scenario, scenario.max_tour_m / double(robots),
                                       "kleiner-team-start-" + std::to_string(k));
    const RobotId id = simulation.add_robot(kleiner_robot(scenario), tour.start,
                                            start_interval_s * double(k));
    simulation.set_path(id, tour.waypoints);
  }
  simulation.run_until_idle();
  return simulation.take_runs();
}

}  // namespace rfidslam::experiments
