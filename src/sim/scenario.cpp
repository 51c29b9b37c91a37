// Scenario runner: tours for every robot, staggered starts, one Simulation.
#include "rfidslam/sim/scenario.hpp"

#include <cmath>
#include <string>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/sim/simulation.hpp"

namespace rfidslam::sim {

namespace {

Tour given_path(const std::vector<Vec2>& waypoints) {
  Tour tour;
  const Vec2& first = waypoints.front();
  tour.waypoints.assign(waypoints.begin() + 1, waypoints.end());
  double yaw = 0.0;
  if (!tour.waypoints.empty()) {
    const Vec2 d = tour.waypoints.front() - first;
    yaw = std::atan2(d.y(), d.x());
  }
  tour.start = Pose2(first, yaw);
  tour.length_m = path_length_m(first, tour.waypoints);
  return tour;
}

Tour tour_for(const TourPlanner& planner, const ScenarioConfig& config, int robot) {
  Rng rng = make_rng(derive_seed(config.seed, static_cast<std::uint64_t>(robot)), "tour");
  if (!config.coverage) return planner.random_tour(config.tour, rng);
  return planner.coverage_tour(config.coverage_tour, planner.random_point(rng));
}

}  // namespace

void ScenarioConfig::validate() const {
  if (robots < 1 || robots > 1000) throw ConfigError("robots: must be in [1, 1000]");
  if (!(stagger_s >= 0.0) || !std::isfinite(stagger_s)) {
    throw ConfigError("stagger_s: must be finite and >= 0");
  }
  if (!(max_time_s > 0.0) || !std::isfinite(max_time_s)) {
    throw ConfigError("max_time_s: must be positive and finite");
  }
  tour.validate();
  coverage_tour.validate();
}

std::vector<Run> simulate_scenario(const world::World& world,
                                   const RobotConfig& robot,
                                   const ScenarioConfig& config) {
  config.validate();
  robot.validate();
  SimulationConfig sim_config;
  sim_config.seed = config.seed;
  sim_config.max_time_s = config.max_time_s;
  sim_config.fading_seed = config.fading_seed;
  Simulation sim(world, sim_config);
  std::vector<Tour> tours;
  if (!config.waypoints.empty()) {
    tours.assign(static_cast<std::size_t>(config.robots), given_path(config.waypoints));
  } else {
    const TourPlanner planner(world,
                              config.coverage ? config.coverage_tour.planner : config.tour.planner);
    for (int i = 0; i < config.robots; ++i) tours.push_back(tour_for(planner, config, i));
  }
  for (int i = 0; i < config.robots; ++i) {
    const Tour& tour = tours[static_cast<std::size_t>(i)];
    const RobotId id = sim.add_robot(robot, tour.start, i * config.stagger_s);
    sim.set_path(id, tour.waypoints);
  }
  sim.run_until_idle();
  std::vector<Run> runs = sim.take_runs();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    RunInfo& info = runs[i].info;
    info.parameters["path"] = !config.waypoints.empty() ? "given"
                              : config.coverage         ? "coverage"
                                                        : "random_tour";
    info.parameters["path_length_m"] = std::to_string(tours[i].length_m);
    info.parameters["robots"] = std::to_string(config.robots);
  }
  return runs;
}

}  // namespace rfidslam::sim
