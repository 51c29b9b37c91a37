// Incremental frontier tracking over an occupancy grid.
#include "rfidslam/explore/frontiers.hpp"

#include <array>

namespace rfidslam::explore {
namespace {

using mapping::CellState;

constexpr std::array<CellIndex, 4> kNeighbours4{{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};

}  // namespace

bool is_frontier_cell(const mapping::OccupancyGrid& grid, const CellIndex& cell) {
  if (grid.state(cell) != CellState::kFree) return false;
  for (const CellIndex& d : kNeighbours4) {
    const CellIndex n{cell.x + d.x, cell.y + d.y};
    if (grid.limits().contains(n) && grid.state(n) == CellState::kUnknown) return true;
  }
  return false;
}

std::vector<CellIndex> find_frontiers_brute_force(const mapping::OccupancyGrid& grid) {
  std::vector<CellIndex> frontiers;
  for (int y = 0; y < grid.limits().height(); ++y) {
    for (int x = 0; x < grid.limits().width(); ++x) {
      if (is_frontier_cell(grid, {x, y})) frontiers.push_back({x, y});
    }
  }
  return frontiers;
}

FrontierTracker::FrontierTracker(const MapLimits& limits) : slot_(limits, kAbsent) {}

bool FrontierTracker::contains(const CellIndex& cell) const {
  return slot_.limits().contains(cell) && slot_.at(cell) != kAbsent;
}

void FrontierTracker::insert(const CellIndex& cell) {
  std::uint32_t& slot = slot_.at(cell);
  if (slot != kAbsent) return;
  slot = static_cast<std::uint32_t>(cells_.size());
  cells_.push_back(cell);
}

void FrontierTracker::erase(const CellIndex& cell) {
  std::uint32_t& slot = slot_.at(cell);
  if (slot == kAbsent) return;
  // Swap with the last entry so removal is O(1).
  const CellIndex moved = cells_.back();
  cells_[slot] = moved;
  slot_.at(moved) = slot;
  cells_.pop_back();
  slot = kAbsent;
}

void FrontierTracker::refresh(const mapping::OccupancyGrid& grid, const CellIndex& cell) {
  if (!slot_.limits().contains(cell)) return;
  if (is_frontier_cell(grid, cell)) {
    insert(cell);
  } else {
    erase(cell);
  }
}

void FrontierTracker::update(const mapping::OccupancyGrid& grid,
                             const std::vector<CellIndex>& changed) {
  for (const CellIndex& cell : changed) {
    refresh(grid, cell);
    for (const CellIndex& d : kNeighbours4) refresh(grid, {cell.x + d.x, cell.y + d.y});
  }
}

void FrontierTracker::rebuild(const mapping::OccupancyGrid& grid) {
  slot_ = GridMap<std::uint32_t>(grid.limits(), kAbsent);
  cells_.clear();
  for (const CellIndex& cell : find_frontiers_brute_force(grid)) insert(cell);
}

}  // namespace rfidslam::explore
