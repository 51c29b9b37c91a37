// OccupancyGrid: a log-odds occupancy grid over GridMap<float> that inserts laser scans by
// ray tracing (hits raise, misses lower the log-odds), classifies cells as unknown / free /
// occupied, and converts to ROS map_server semantics (GridMap<std::int8_t>, -1 unknown).
#pragma once

#include <cstdint>
#include <vector>

#include "rfidslam/core/grid_map.hpp"
#include "rfidslam/core/pose2.hpp"
#include "rfidslam/core/run_data.hpp"

namespace rfidslam::mapping {

/// What a cell is known to be.
enum class CellState : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

/// Log-odds increments, clamps and classification thresholds.
struct OccupancyGridConfig {
  float log_odds_hit = 0.85f;         ///< added on a beam end (p = 0.7) [-]
  float log_odds_miss = -0.4f;        ///< added on a cell a beam passes (p = 0.4) [-]
  float log_odds_min = -2.0f;         ///< clamp, so that a cell can change its mind [-]
  float log_odds_max = 3.5f;          ///< clamp [-]
  float occupied_threshold = 0.4f;    ///< log-odds above: occupied [-]
  float free_threshold = -0.2f;       ///< log-odds below: free [-]
  double min_range_m = 0.02;          ///< shorter readings are ignored [m]
  /// Beams reading >= the scan's range_max_m clear free space up to this distance (0 = not at
  /// all), since a max-range reading says nothing was there (or glass) [m].
  double max_range_clear_m = 4.0;
  /// A beam without a return stops clearing at the first cell already known to be occupied:
  /// a dropout cannot have seen through a wall, and clearing on would paint free streaks
  /// through walls into the space behind them.
  bool no_return_stops_at_occupied = true;
  /// Throws ConfigError naming the bad fields.
  void validate() const;
};

/// A log-odds occupancy grid; scans are inserted from a pose in the grid's world frame.
class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  /// Throws ConfigError for an invalid config.
  explicit OccupancyGrid(const MapLimits& limits, const OccupancyGridConfig& config = {});

  const MapLimits& limits() const { return log_odds_.limits(); }
  const OccupancyGridConfig& config() const { return config_; }
  const GridMap<float>& log_odds() const { return log_odds_; }

  /// Inserts one scan taken by a laser at T_world_laser. Each cell is updated at most once
  /// per scan (a hit wins over a miss). Returns the cells whose CellState changed.
  std::vector<CellIndex> insert_scan(const Pose2& T_world_laser, const LaserScan& scan);

  /// Inserts one beam from origin to end: misses on the cells before, a hit on end's cell when
  /// `hit`. Appends the cells whose state changed to `changed`.
  void insert_ray(const Vec2& origin, const Vec2& end, bool hit, std::vector<CellIndex>& changed);

  /// Sets a cell's log-odds directly (map merging, bumper hits); returns true when its state
  /// changed. Clamped to [log_odds_min, log_odds_max].
  bool set_log_odds(const CellIndex& cell, float value);

  /// State of a cell; cells outside the grid are unknown.
  CellState state(const CellIndex& cell) const;
  bool is_known(const CellIndex& cell) const { return state(cell) != CellState::kUnknown; }
  /// Number of cells in each state.
  std::size_t count(CellState s) const;

  /// ROS semantics: -1 unknown, else round(100 * p) with p = 1 - 1 / (1 + exp(log_odds)).
  GridMap<std::int8_t> to_ros() const;

 private:
  CellState classify(float log_odds) const;
  /// Applies an increment once per scan; returns true when the state changed.
  bool update(const CellIndex& cell, float delta);

  OccupancyGridConfig config_;
  GridMap<float> log_odds_;
  GridMap<std::uint32_t> last_update_;  ///< scan stamp of the last update of each cell
  std::uint32_t stamp_ = 1;
};

/// The cells a segment from a to b passes, in order, from a's cell to b's cell inclusive
/// (exact grid traversal, Amanatides-Woo; both ends may lie outside the grid).
std::vector<CellIndex> cells_on_segment(const MapLimits& limits, const Vec2& a, const Vec2& b);

}  // namespace rfidslam::mapping
