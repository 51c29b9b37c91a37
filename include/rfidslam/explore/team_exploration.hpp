// A team exploration run: robots start one after another at random free positions, each maps
// with its laser (world ray casting), selects frontier targets (Eq. 6) and drives kinematically
// along its plan; with kRfid they drop HF tags and synchronise through them (Algorithms 1-2,
// 2048-bit codec, writes that may be cut short); victims are found when seen. Ends at the
// coverage target or the time limit. Measures explored area, distances, score, overlap.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "rfidslam/core/grid_map.hpp"
#include "rfidslam/core/ids.hpp"
#include "rfidslam/core/run_data.hpp"
#include "rfidslam/explore/explore_config.hpp"
#include "rfidslam/explore/plan_log.hpp"
#include "rfidslam/explore/tag_codec.hpp"
#include "rfidslam/world/world.hpp"

namespace rfidslam::explore {

/// What one robot did.
struct RobotTrack {
  RobotId id;
  double start_s = 0.0;
  std::vector<StampedPose> path;  ///< one pose per simulation step while active
  double distance_m = 0.0;
  double explored_m2 = 0.0;  ///< free area this robot's laser saw first
  /// Free area this robot's laser added to its own map, first or after others (kFull: the
  /// predecessor's map it started with is not counted; kRadio: nor what came by radio)
  double seen_m2 = 0.0;
  /// When it first learnt of another robot (kRfid: a tag holding others' visits or frontier
  /// cells; kFull: its start, with the predecessor's map; kRadio: the first exchange); NaN: never
  double first_news_s = std::numeric_limits<double>::quiet_NaN();
  int tags_dropped = 0;
  int tags_beside_unread = 0;  ///< dropped within the spacing of a tag it had never read
  /// Coarse maps on the tags (kRfid with TagMemoryConfig::coarse_cells > 0): the area of the
  /// coarse cells it read as explored on tags by the end of the run; NaN without coarse maps
  double coarse_read_m2 = std::numeric_limits<double>::quiet_NaN();
  int tag_reads = 0;
  int plans = 0;
  int timeouts = 0;
  int bumps = 0;           ///< drove into something its map did not show (glass, debris)
  int escapes = 0;         ///< backed off along its own trail (bumping again, or stuck)
  int stuck = 0;           ///< the progress watchdog fired (no kProgressM in kStuckS)
  int blacklisted = 0;
  double idle_s = 0.0;     ///< time without any reachable frontier
};

struct DroppedTag {
  TagId id;
  Vec2 position = Vec2::Zero();
  RobotId dropper;
  double t_s = 0.0;
};

struct FoundVictim {
  std::uint32_t id = 0;
  Vec2 position = Vec2::Zero();
  RobotId robot;
  double t_s = 0.0;
};

struct CoverageSample {
  double t_s = 0.0;
  double explored_m2 = 0.0;
};

/// Tag traffic of the run.
struct TagTraffic {
  std::size_t transactions = 0;   ///< reads of a tag by a passing or dropping robot
  std::size_t full_writes = 0;
  std::size_t partial_writes = 0;  ///< the robot left before the write finished
  std::size_t visited_dropped = 0;   ///< entries that did not fit, summed over writes
  std::size_t frontiers_dropped = 0;
  DecodeCounts decoded;              ///< by status: ok, blank, bad_crc (partial writes), ...
};

struct ExplorationResult {
  double free_area_m2 = 0.0;    ///< explorable area (largest free component, on the map grid)
  double explored_m2 = 0.0;     ///< free area seen by any robot's laser
  double coverage = 0.0;        ///< explored / free
  double distance_m = 0.0;      ///< summed over robots
  double score = 0.0;           ///< explored_m2 / distance_m (Kleiner's exploration score)
  double overlap = 0.0;         ///< share of the explored area seen by two or more robots
  double end_s = 0.0;
  bool coverage_reached = false;
  std::vector<RobotTrack> robots;
  std::vector<DroppedTag> tags;
  std::vector<FoundVictim> victims_found;
  std::size_t victim_count = 0;
  std::vector<CoverageSample> coverage_over_time;  ///< every 10 s
  GridMap<float> first_seen_s;  ///< when each free cell was first seen (+inf: never)
  GridMap<std::int8_t> team_map;  ///< all robots' maps merged, ROS semantics
  TagTraffic tag_traffic;
  std::size_t plans = 0;  ///< target selections over all robots
};

/// What a run needs of its world that depends neither on the seed nor on the coordination: the
/// robots' map grid, the explorable cells on it, and the cells a robot may start at (a distance
/// transform of the whole world). Made once per world and footprint, shared by many runs
/// (kleiner-fig3c explores 100 start draws in four modes on each map).
struct ExplorationSite {
  double robot_radius_m = 0.0;  ///< the footprint, map resolution and margin it was made for
  double map_resolution_m = 0.0;
  double map_margin_m = 0.0;
  MapLimits limits;                   ///< the robots' map grid
  GridMap<std::uint8_t> explorable;   ///< 1: cell centre in the world's largest free component
  std::vector<Vec2> start_positions;  ///< world cell centres with room to start a robot
};

/// Throws std::invalid_argument for a world without room to start a robot.
ExplorationSite make_exploration_site(const world::World& world, const ExploreConfig& config);

/// Runs one team exploration of `world`. Same world, config and seed give the same result.
/// With `plan_log`, every target selection is appended to it (the run is the same: the
/// searches then score every reachable frontier, which costs time). Throws ConfigError for an
/// invalid config and std::invalid_argument for a world without room to start the robots.
ExplorationResult run_team_exploration(const world::World& world,
                                       const ExploreConfig& config,
                                       std::uint64_t seed,
                                       std::vector<PlanRecord>* plan_log = nullptr);
/// The same with the site of `world` made beforehand (the same result as above); throws
/// std::invalid_argument when the site was made for another footprint or map grid.
ExplorationResult run_team_exploration(const world::World& world,
                                       const ExplorationSite& site,
                                       const ExploreConfig& config,
                                       std::uint64_t seed,
                                       std::vector<PlanRecord>* plan_log = nullptr);

}  // namespace rfidslam::explore
