// Shortest paths on a cost grid (8-connected): A* between two cells and Dijkstra from one cell to
// all. Generic over any float cost grid, so it also plans on a robot's own map.
#pragma once

#include <optional>
#include <vector>

#include "rfidslam/core/grid_map.hpp"

namespace rfidslam::world {

/// Step cost model. cost >= 1 is a per-cell multiplier; +inf (or any non-finite) = blocked.
/// A step between 4-neighbours costs resolution * (c_a + c_b) / 2, a diagonal step
/// sqrt(2) * resolution * (c_a + c_b) / 2, and a diagonal step is allowed only when both cells
/// it cuts past are passable (no squeezing through a corner). Costs are in metres.

/// A* from start to goal (inclusive). nullopt when either end is blocked or outside the grid or
/// the goal is unreachable. Throws std::invalid_argument for a negative or NaN cost.
std::optional<std::vector<CellIndex>> plan_path(const GridMap<float>& cost,
                                                CellIndex start,
                                                CellIndex goal);

/// Dijkstra: travel cost [m] from start to every cell (+inf where unreachable or blocked; all
/// +inf when start is blocked or outside). Throws std::invalid_argument for a negative or NaN
/// cost.
GridMap<float> travel_cost_from(const GridMap<float>& cost, CellIndex start);

/// Cost [m] of a path of cells under the step model above (+inf if any step is not allowed).
double path_cost_m(const GridMap<float>& cost, const std::vector<CellIndex>& path);

}  // namespace rfidslam::world
