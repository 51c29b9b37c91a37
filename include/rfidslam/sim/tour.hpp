// Tours through a world's free space for simulated robots: random tours of a given length
// (goal to goal, so they loop and overlap like Vorst's 13 trajectories), search tours that cover
// the whole free space (Kleiner's worlds), all planned with the world's A* on an inflated
// obstacle-distance cost so that paths keep clear of walls.
#pragma once

#include <cstdint>
#include <vector>

#include "rfidslam/core/pose2.hpp"
#include "rfidslam/core/random.hpp"
#include "rfidslam/world/generator.hpp"
#include "rfidslam/world/world.hpp"

namespace rfidslam::sim {

/// How paths are planned.
struct PlannerConfig {
  double clearance_m = 0.40;        ///< cells closer than this to a non-free cell are blocked
  double comfort_m = 0.5;           ///< cells closer than clearance + comfort cost more [m]
  double near_wall_cost = 3.0;      ///< extra cost multiplier right at the clearance [-]
  double waypoint_spacing_m = 0.2;  ///< one waypoint every this along a planned path [m]
  void validate() const;
};

/// Random goal-to-goal tour.
struct TourConfig {
  double length_m = 150.0;  ///< planned length [m]; the last leg is cut to hit it
  double min_leg_m = 5.0;   ///< goals at least this far (straight line) from the previous one
  PlannerConfig planner;
  void validate() const;
};

/// Search tour: visit the nearest uncovered place until everything is covered.
struct CoverageConfig {
  double sensor_radius_m = 2.0;  ///< free space within this of the path counts as covered
  double covered_share = 0.95;   ///< stop when this share of the reachable space is covered
  double max_length_m = 5000.0;  ///< stop anyway after this length
  PlannerConfig planner;
  void validate() const;
};

/// Lateral wander of a manually steered robot about its planned path (Vorst 2010, Sect. V: "The
/// robot was steered manually"): a driver neither keeps the centre line nor retraces a corridor
/// on the same lane. The offset along the path's normal is a smooth stationary Gaussian process
/// over travelled distance s (second-order Gauss-Markov: N(0, sigma^2) at every point,
/// correlation (1 + |ds| / l) exp(-|ds| / l), l = correlation_m, slope do/ds of rms sigma / l),
/// so a revisit after a few correlation lengths is offset independently (rms difference
/// sigma * sqrt(2)); each waypoint is pulled back towards the planned path until it and the
/// segment from the previous one are drivable with the planner's clearance.
struct WanderConfig {
  double sigma_m = 0.0;        ///< stationary std of the lateral offset [m]; 0 = off (planned)
  double correlation_m = 1.5;  ///< l [m]: correlation 0.74 at 1.5 m, 0.41 at 3 m, 0.09 at 6 m
  void validate() const;
};

/// A start pose and the waypoints to follow.
struct Tour {
  Pose2 start;
  std::vector<Vec2> waypoints;
  double length_m = 0.0;  ///< of the planned path
};

/// Plans on one world: cost grid and the free space reachable from a start.
class TourPlanner {
 public:
  /// Throws ConfigError for a bad config, std::invalid_argument when no cell is drivable with
  /// the clearance.
  TourPlanner(const world::World& world, const PlannerConfig& config);

  /// A random drivable point with the clearance, in the largest reachable region.
  Vec2 random_point(Rng& rng) const;
  /// Planned path from a to b as waypoints (a excluded), or empty when b is unreachable.
  std::vector<Vec2> plan(const Vec2& a, const Vec2& b) const;
  /// Random tour from `start` (nullopt: a random start).
  Tour random_tour(const TourConfig& config, Rng& rng, const Vec2* start = nullptr) const;
  /// `tour` with its start and waypoints offset laterally by `config` (see WanderConfig),
  /// drawing from `rng`; the tour unchanged (and no draw) when config.sigma_m is 0.
  Tour wander(const Tour& tour, const WanderConfig& config, Rng& rng) const;
  /// Whether a robot centred at p keeps the planner's clearance (its cost cell is finite).
  bool drivable(const Vec2& p) const;
  /// Coverage (search) tour from `start`.
  Tour coverage_tour(const CoverageConfig& config, const Vec2& start) const;
  /// Centres of the reachable cells.
  const std::vector<Vec2>& reachable_points() const { return reachable_; }

 private:
  PlannerConfig config_;
  GridMap<float> cost_;
  std::vector<Vec2> reachable_;
  std::vector<Vec2> coverage_points_;  ///< reachable, on a coarser lattice
};

/// Path length of start + waypoints [m].
double path_length_m(const Vec2& start, const std::vector<Vec2>& waypoints);

/// A Vorst-like building (Vorst 2010): 195 m^2 of corridors, rooms and shelf aisles with about
/// 400 UHF tags on walls and shelves, firm ground (no slip zones, no debris).
world::FloorPlanConfig vorst_floor_plan(std::uint64_t seed);

/// Vorst 2010: 13 tours of 68 .. 295 m (evenly spaced lengths) through one world, each from a
/// random start, from streams derived from `seed`. With wander.sigma_m > 0 each planned tour is
/// then offset by TourPlanner::wander from a stream of its own ("vorst_wander"), so the
/// planned routes are the same at every wander and the offsets at different sigma are the same
/// draws scaled (before the clearance clips them).
std::vector<Tour> vorst_tours(const world::World& world,
                              std::uint64_t seed,
                              const PlannerConfig& planner = {},
                              const WanderConfig& wander = {});

}  // namespace rfidslam::sim
