// Queries on a World: drivable cells, free components and area, distance to obstacles, and the
// traversal cost grid used by planners.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "rfidslam/core/grid_map.hpp"
#include "rfidslam/core/types.hpp"
#include "rfidslam/world/world.hpp"

namespace rfidslam::world {

/// True when p lies in a kFree cell of the grid (slip zones are drivable too).
bool is_drivable(const World& world, const Vec2& p);

/// Number of kFree cells.
std::size_t free_cell_count(const World& world);

/// 4-connected components of the cells with mask != 0.
struct Components {
  GridMap<std::uint32_t> labels;   ///< 0 outside the mask, else 1..n
  std::vector<std::size_t> sizes;  ///< cells per label; sizes[0] = 0
};
Components label_components(const GridMap<std::uint8_t>& mask);

/// Mask of the largest 4-connected component of kFree cells (1 = in it). Ties go to the
/// component found first in row-major order.
GridMap<std::uint8_t> largest_free_component(const World& world);

/// Area of the largest 4-connected free component [m^2].
double free_area_m2(const World& world);

/// Exact Euclidean distance [m] from each cell centre to the nearest non-free cell centre
/// (Felzenszwalb & Huttenlocher 2012); 0 on non-free cells. Cells outside the grid are not
/// obstacles; a grid without any non-free cell gives +inf everywhere.
GridMap<float> obstacle_distance(const World& world);

/// Exact Euclidean distance transform of a mask: distance [m] from each cell centre to the
/// nearest cell with mask != 0 (+inf when the mask is empty).
GridMap<float> distance_to_mask(const GridMap<std::uint8_t>& mask);

/// Sizes and counts of a world, for reports (`rfidslam world info`).
struct WorldSummary {
  int width = 0, height = 0;         ///< cells
  double resolution_m = 0.0;
  double extent_m2 = 0.0;            ///< grid area
  double free_area_m2 = 0.0;         ///< largest free component
  double all_free_m2 = 0.0;          ///< every kFree cell
  double slip_area_m2 = 0.0;         ///< slip cells that are free
  std::array<std::size_t, 6> material_cells{};  ///< cells per Material code
  std::size_t uhf_tags = 0, hf_tags = 0, victims = 0;
};
WorldSummary summarize(const World& world);

/// How a World becomes a cost grid for the grid planner.
struct TraversalCostConfig {
  double robot_radius_m = 0.25;  ///< cells closer than this to a non-free cell are blocked [m]
  double comfort_m = 0.5;        ///< cells closer than radius + comfort cost more [m]
  double near_wall_cost = 3.0;   ///< extra multiplier right at robot_radius, fading to 0 [-]
  void validate() const;
};

/// Cost multiplier grid (1 in the open, up to 1 + near_wall_cost near walls, +inf blocked).
GridMap<float> traversal_cost(const World& world, const TraversalCostConfig& config);

}  // namespace rfidslam::world
