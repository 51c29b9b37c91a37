// A whole simulated scenario as the `rfidslam simulate` command runs it: one or several robots
// in one world, each on a given path, a random tour with loops, or a coverage (search) tour,
// started one after another; returns one Run per robot.
#pragma once

#include <cstdint>
#include <vector>

#include "rfidslam/core/run_data.hpp"
#include "rfidslam/sim/robot_config.hpp"
#include "rfidslam/sim/tour.hpp"
#include "rfidslam/world/world.hpp"

namespace rfidslam::sim {

/// What the robots do.
struct ScenarioConfig {
  std::uint64_t seed = 1;         ///< master seed (tours, starts, sensors)
  int robots = 1;                 ///< robots in the world
  double stagger_s = 0.0;         ///< robot i starts at i * stagger_s [s]
  std::vector<Vec2> waypoints;    ///< given path (robots start at its first point); else tours
  bool coverage = false;          ///< without waypoints: search tours instead of random tours
  TourConfig tour;                ///< random tours (length, legs, planner)
  CoverageConfig coverage_tour;   ///< search tours
  double max_time_s = 36000.0;    ///< simulated time limit [s]
  std::uint64_t fading_seed = 0;  ///< UHF fading field of the world (see SimulationConfig)
  void validate() const;
};

/// Runs the scenario. Throws ConfigError for bad configs, std::invalid_argument when the world
/// has no drivable space with the planner's clearance or the path's start is not drivable.
std::vector<Run> simulate_scenario(const world::World& world,
                                   const RobotConfig& robot,
                                   const ScenarioConfig& config);

}  // namespace rfidslam::sim
