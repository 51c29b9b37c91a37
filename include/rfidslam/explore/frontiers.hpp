// Frontier cells of an occupancy grid (free cells with an unknown 4-neighbour inside the grid),
// kept up to date incrementally from the cells whose state changed, and a brute-force scan
// used as the oracle in tests.
#pragma once

#include <cstdint>
#include <vector>

#include "rfidslam/core/grid_map.hpp"
#include "rfidslam/mapping/occupancy_grid.hpp"

namespace rfidslam::explore {

/// True when cell is free and has an unknown 4-neighbour inside the grid. Cells outside the
/// grid do not count as unknown: the grid covers the area to explore, so a frontier at its edge
/// could never be explored and would keep a robot busy forever.
bool is_frontier_cell(const mapping::OccupancyGrid& grid, const CellIndex& cell);

/// Every frontier cell, by a full scan in row-major order (oracle for FrontierTracker).
std::vector<CellIndex> find_frontiers_brute_force(const mapping::OccupancyGrid& grid);

/// The set of frontier cells of one grid, updated from change lists in O(changed cells).
class FrontierTracker {
 public:
  FrontierTracker() = default;
  explicit FrontierTracker(const MapLimits& limits);

  /// Re-examines the changed cells and their 4-neighbours (the only cells whose frontier
  /// status can change when those cells change state).
  void update(const mapping::OccupancyGrid& grid, const std::vector<CellIndex>& changed);
  /// Rebuilds from scratch (after replacing the whole grid, e.g. a received map).
  void rebuild(const mapping::OccupancyGrid& grid);

  /// The frontier cells, in no particular order.
  const std::vector<CellIndex>& cells() const { return cells_; }
  bool contains(const CellIndex& cell) const;
  std::size_t size() const { return cells_.size(); }

 private:
  void refresh(const mapping::OccupancyGrid& grid, const CellIndex& cell);
  void insert(const CellIndex& cell);
  void erase(const CellIndex& cell);

  static constexpr std::uint32_t kAbsent = 0xffffffffu;
  GridMap<std::uint32_t> slot_;  ///< position in cells_, or kAbsent
  std::vector<CellIndex> cells_;
};

}  // namespace rfidslam::explore
