// Kleiner et al. (2006) scenarios: a generated building of a requested area, the "kleiner"
// robot (HF reader and tag dropper, laser, IMU) at one of the five odometry noise levels,
// driving a search tour that covers the building (and so passes its own tags again).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "rfidslam/core/run_data.hpp"
#include "rfidslam/sim/odometry_noise.hpp"
#include "rfidslam/sim/robot_config.hpp"
#include "rfidslam/world/world.hpp"

namespace rfidslam::experiments {

struct KleinerScenario {
  double area_m2 = 263.0;
  sim::OdometryNoiseLevel noise = sim::OdometryNoiseLevel::kMedium;
  std::uint64_t world_seed = 1;  ///< the building
  std::uint64_t run_seed = 1;    ///< start, tour and sensor noise
  double covered_share = 0.9;    ///< of the reachable space the search tour covers
  double max_tour_m = 2000.0;
  bool slip_zones = true;
  /// After the search tour the robot drives back along it to its start (to report at the
  /// entry), passing its tags again in reverse order: every tag of the way out closes a loop.
  bool return_to_start = false;
  /// The robot's tag dropper; nullopt: the "kleiner" preset's (sparse: ~14 tags on 263 m^2).
  std::optional<sim::TagDropperConfig> dropper;
};

/// A denser dropper, towards the paper's robot (Kleiner et al. report ~50 tags dropped on the
/// 263 m^2 map, Sec. VI; the preset drops ~14 there): the same rule (likelier where few tags
/// are near and obstacles are close on both sides, i.e. in corridors and doors, where the
/// robot passes again), with tags counted as local within 1.5 m instead of 2.5 m and a
/// drop chance of 0.4 instead of 0.12 per check. The magazine (100) is unchanged, so on
/// 1240 m^2 it runs empty halfway (docs/tags.md, session 4).
sim::TagDropperConfig dense_dropper();

/// The robot of a scenario: the kleiner preset at the scenario's encoder noise and dropper, the
/// tag dropped under the HF antenna.
sim::RobotConfig kleiner_robot(const KleinerScenario& scenario);

/// The building of a scenario (same world_seed and area, same building).
world::World kleiner_world(const KleinerScenario& scenario);

/// Simulates one run of the scenario in `world` (from kleiner_world).
Run simulate_kleiner_run(const world::World& world, const KleinerScenario& scenario);

/// A team in one world: `robots` Kleiner robots start one after another (every
/// start_interval_s) at random free places, each on its own search tour (at most
/// max_tour_m / robots long), and read each other's dropped tags. One Run per robot, each in
/// its own time.
std::vector<Run> simulate_kleiner_team(const world::World& world, const KleinerScenario& scenario,
                                       std::size_t robots, double start_interval_s = 60.0);

}  // namespace rfidslam::experiments

#include "rfidslam/experiments/registry.hpp"

namespace rfidslam::experiments {

/// Fig. 3a/3b: position error of raw odometry, of the tracker (odometry + IMU + slip
/// detector, no scan matching) and of the tag-corrected trajectory (linear Lu & Milios), on
/// generated buildings of 263, 589 and 1240 m^2 at the five odometry noise levels. Further
/// dimensions: tracker (odometry | laser), drops (preset | dense dropper) and tour (search |
/// return: back along the tour to the start); the paper's protocol is odometry, preset, search.
Experiment kleiner_fig3ab_experiment();

/// The same on three worlds from ../shared/datasets/maps of similar size (HouseExpo 262 and
/// 553 m^2, Willow Garage 1333 m^2); the folder is $RFIDSLAM_DATASETS or ../shared/datasets.
Experiment kleiner_fig3ab_maps_experiment();

/// Team map merging: 1, 2 or 3 robots (medium noise) start one after another at random places
/// of the 589 and 1240 m^2 buildings, each on its own search tour; tag SLAM merges them through
/// the tags they share. Per run: whether all merged, the team's error under one alignment
/// (team_error_m), the robots' own errors, the merged tag map's error.
Experiment kleiner_team_experiment();

/// Computation time of the linear correction as the tag graph grows from 50 to 10^5 tags
/// (synthetic lattice buildings passed twice), beside the paper's 2.19 s (589 m^2) and 9.87 s
/// (1240 m^2) on a Pentium 4.
Experiment kleiner_timing_experiment();

}  // namespace rfidslam::experiments
