// One exploring robot's knowledge and decisions: its occupancy grid from its laser, frontier
// cells kept incrementally, a planning cost grid with the footprint inflated softly (a cost
// multiplier near walls, updated from the same change lists), its tag memory (V_r, F_o), and target selection by Kleiner's Eq. 6,
// f* = argmax U(f) - beta C(f), with C from Dijkstra (world::travel_cost_from).
#pragma once

#include <optional>
#include <vector>

#include "rfidslam/core/grid_map.hpp"
#include "rfidslam/core/ids.hpp"
#include "rfidslam/core/pose2.hpp"
#include "rfidslam/explore/explore_config.hpp"
#include "rfidslam/explore/frontiers.hpp"
#include "rfidslam/explore/tag_memory.hpp"
#include "rfidslam/mapping/occupancy_grid.hpp"

namespace rfidslam::explore {

/// A selected target and the way there.
struct Plan {
  CellIndex target;
  Vec2 target_m = Vec2::Zero();
  std::vector<Vec2> waypoints;  ///< from the robot's cell to the target, shortcut where free
  double cost_m = 0.0;          ///< C(f*) [m]
  double utility = 0.0;         ///< U(f*)
  std::size_t candidates = 0;   ///< frontier cells whose utility was evaluated
};

/// One frontier cell as Eq. 6 scored it.
struct ScoredFrontier {
  CellIndex cell;
  Vec2 position_m = Vec2::Zero();
  double k = 0.0;         ///< k(f)
  double penalty = 0.0;   ///< the visit penalty: U(f) = k(f) - penalty
  double cost_m = 0.0;    ///< C(f) [m]
  double score = 0.0;     ///< U(f) - beta C(f)
  bool inflated = false;  ///< next to a wall (a target only when no clear frontier is reachable)
};

/// What a target selection weighed (for the plan log): the chosen frontier cell and the best
/// one on another frontier (another 8-connected cluster of frontier cells) among the cells
/// Eq. 6 chose from (clear ones, or inflated ones when no clear one is reachable).
struct TargetReport {
  std::optional<ScoredFrontier> chosen;
  std::optional<ScoredFrontier> runner_up;
  std::size_t cluster_cells = 0;  ///< frontier cells in the chosen cell's cluster
  std::size_t reachable = 0;      ///< reachable, not blacklisted frontier cells (both kinds)
};

class RobotExplorer {
 public:
  /// `limits`: the grid of the robot's map. Throws ConfigError for an invalid config.
  RobotExplorer(RobotId id, const MapLimits& limits, const ExploreConfig& config);

  RobotId id() const { return id_; }
  const mapping::OccupancyGrid& map() const { return map_; }
  const FrontierTracker& frontiers() const { return frontiers_; }
  const GridMap<float>& cost_grid() const { return cost_; }
  const RobotMemory& memory() const { return memory_; }
  RobotMemory& memory() { return memory_; }
  /// Every cell whose state changed, in order (what a radio exchange sends on).
  const std::vector<CellIndex>& change_log() const { return change_log_; }

  /// Integrates one laser scan taken at T_world_laser; returns the cells whose state changed.
  std::vector<CellIndex> insert_scan(const Pose2& T_world_laser, const LaserScan& scan);
  /// The robot bumped into something at p (glass, low debris): never plan through that cell.
  /// Returns false when the cell was marked already (or lies outside the map).
  bool mark_blocked(const Vec2& p);
  /// The robot's centre drove from a to b: the cells it passed are drivable whatever the map
  /// shows later (a wall seen more precisely can make a door it came through look like a gap
  /// narrower than the footprint), so they are never blocked, only inflated (docs: traps).
  void mark_driven(const Vec2& a, const Vec2& b);
  /// Copies the given cells of another robot's map where they are unknown here. Returns how
  /// many cells changed.
  std::size_t merge_cells(const mapping::OccupancyGrid& other, const std::vector<CellIndex>& cells);
  /// Copies every known cell of another map that is unknown here (same limits required).
  std::size_t merge_map(const mapping::OccupancyGrid& other);

  /// Frontiers within blacklist_radius_m of p are no longer selected.
  void blacklist(const Vec2& p);
  bool is_blacklisted(const CellIndex& cell) const;

  /// Eq. 6 over the reachable, not blacklisted frontier cells where the footprint is clear
  /// (cost 1), or, when no such cell is reachable, over those next to a wall (inflated);
  /// nullopt when there is none.
  /// One Dijkstra from the robot's cell settles cells in order of travel cost and evaluates
  /// each frontier as it is settled; it stops once even the largest utility (1 with frontiers
  /// of others in F_o, else 0) minus beta times the cost reached cannot beat the best so far.
  /// Ties go to the cheaper cell, then row-major order.
  std::optional<Plan> select_target(const Vec2& position, double t_s) const;
  /// The same plan, and in `report` what it weighed. The search then runs to the end instead
  /// of stopping early (every reachable frontier is scored, so the runner-up is exact), which
  /// costs time but chooses the same target.
  std::optional<Plan> select_target(const Vec2& position, double t_s, TargetReport& report) const;
  /// True when a waypoint from index `from` on lies in a blocked cell now.
  bool path_blocked(const std::vector<Vec2>& waypoints, std::size_t from) const;
  /// Not yet explored by this robot: an unknown map cell within the memory bucket around p
  /// (Algorithm 2's test, at the tags' resolution).
  bool is_open(const Vec2& p) const;
  /// True when this robot's own map shows the coarse lattice cell (memory().coarse_limits())
  /// explored: known free cells, no frontier cell, and at most
  /// config.memory.coarse_max_unknown of its map cells (those whose centres lie in it) unknown.
  bool coarse_explored(const CellIndex& lattice_cell) const;
  /// This robot's frontier cells (centres) within radius of p.
  std::vector<Vec2> frontiers_within(const Vec2& p, double radius) const;
  /// Distance [m] from p to the nearest occupied map cell along direction angle, up to max_m.
  double free_distance(const Vec2& p, double angle_rad, double max_m) const;

 private:
  void apply_changes(const std::vector<CellIndex>& changed);
  void refresh_cost(const CellIndex& cell);
  /// Occupied or bumped (false outside the grid).
  bool blocking(const CellIndex& cell) const;
  /// Planner cost multiplier of a cell: the cost grid, 1 for near_start_ cells during a search,
  /// +inf outside the grid.
  double cell_cost(const CellIndex& cell) const;
  bool passable(const CellIndex& cell) const;
  /// Travel cost [m] of the last search (+inf where it did not reach).
  double travel(const CellIndex& cell) const;
  /// select_target with the start's surroundings opened (`scored`: as in search).
  std::optional<Plan> select(const Vec2& position, double t_s,
                             std::vector<ScoredFrontier>* scored) const;
  /// Eq. 6 by one Dijkstra from start (near_start_ set). With `scored`, every reachable
  /// frontier cell's terms are appended to it and the search does not stop early.
  std::optional<Plan> search(const CellIndex& start, double t_s,
                             std::vector<ScoredFrontier>* scored) const;
  /// The cells of the 8-connected cluster of frontier cells around `cell`.
  std::vector<CellIndex> frontier_cluster(const CellIndex& cell) const;
  std::vector<Vec2> extract_path(const CellIndex& start, const CellIndex& goal) const;

  RobotId id_;
  ExploreConfig config_;
  mapping::OccupancyGrid map_;
  FrontierTracker frontiers_;
  GridMap<std::uint16_t> inflation_;  ///< occupied or bumped cells within the robot radius
  static constexpr std::uint8_t kBumped = 1;   ///< the robot bumped into this cell
  static constexpr std::uint8_t kCounted = 2;  ///< this cell is counted in inflation_
  static constexpr std::uint8_t kDriven = 4;   ///< the robot's centre passed this cell
  GridMap<std::uint8_t> flags_;
  GridMap<std::uint8_t> blacklisted_;
  /// 1 = clear, inflated_cost = a wall on one side within the radius, +inf = blocked or a gap
  /// narrower than the footprint (grid planner model)
  GridMap<float> cost_;
  std::vector<CellIndex> disk_;       ///< offsets within the robot radius
  RobotMemory memory_;
  std::vector<CellIndex> change_log_;
  // Search buffers, reused (only the cells a search touched are reset).
  mutable std::vector<double> travel_;          ///< per linear cell [m]
  mutable std::vector<std::uint32_t> touched_;  ///< linear cells with finite travel_
  mutable GridMap<std::uint8_t> near_start_;    ///< 1 = passable around the start this search
};

}  // namespace rfidslam::explore
