// Simulation of one or several robots in one world, stepped in lockstep: each robot follows
// its waypoints and records its own Run (wheel ticks, IMU, laser, HF reads and drops, UHF
// inquiries, dead-reckoned odometry and ground truth). Tags dropped by one robot can be read
// by the others. Deterministic: the same world, robots, paths and seed give identical Runs.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "rfidslam/core/run_data.hpp"
#include "rfidslam/sim/robot_config.hpp"
#include "rfidslam/world/world.hpp"

namespace rfidslam::sim {

/// Settings of a whole simulation.
struct SimulationConfig {
  std::uint64_t seed = 1;
  double step_s = 0.02;         ///< integration step [s]; sensor periods are rounded to it
  double max_time_s = 36000.0;  ///< run_until_idle stops here [s]
  /// Seed of the UHF fading field, mixed with the world's name: the field belongs to the world,
  /// so keep it fixed for all runs in one world (it does not change with `seed`).
  std::uint64_t fading_seed = 0;
  void validate() const;
};

/// What happened to a robot, for callers that drive it step by step (exploration).
struct RobotStatus {
  Pose2 pose;        ///< ground truth
  bool idle = true;  ///< no waypoints left
  bool slipping = false;
  bool stuck = false;
  double distance_m = 0.0;  ///< travelled (ground truth) [m]
  int tags_left = 0;        ///< in the dropper's magazine
};

class Simulation {
 public:
  /// Copies the world (dropped tags are added to the copy). Throws ConfigError on a bad config.
  Simulation(const world::World& world, const SimulationConfig& config);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Adds a robot that appears at `start` at simulation time start_time_s (its Run's time 0).
  /// Throws ConfigError for a bad robot config, std::invalid_argument for a start pose that is
  /// not drivable.
  RobotId add_robot(const RobotConfig& robot, const Pose2& start, double start_time_s = 0.0);
  /// Replaces the robot's remaining waypoints.
  void set_path(RobotId robot, std::vector<Vec2> waypoints);
  /// Advances every robot by one step.
  void step();
  /// Steps until every robot is idle (or max_time_s). Returns the simulated time.
  double run_until_idle();

  double time_s() const;
  std::size_t robot_count() const;
  RobotStatus status(RobotId robot) const;
  /// The robot's streams so far (tag_truth is filled in by take_runs).
  const Run& run(RobotId robot) const;
  /// Moves out every robot's Run, with tag_truth and victim_truth of the final world.
  std::vector<Run> take_runs();
  /// The world including the tags dropped so far.
  const world::World& world() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One robot following `waypoints` from `start` until it reaches the last one.
Run simulate_robot(const world::World& world,
                   const RobotConfig& robot,
                   const Pose2& start,
                   const std::vector<Vec2>& waypoints,
                   const SimulationConfig& config);

}  // namespace rfidslam::sim
