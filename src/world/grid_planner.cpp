// A* (Hart, Nilsson & Raphael 1968) with the octile-distance heuristic, and Dijkstra, both on an
// 8-connected grid with a binary heap.
#include "rfidslam/world/grid_planner.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <utility>

namespace rfidslam::world {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSqrt2 = 1.4142135623730951;
constexpr std::uint32_t kNoParent = UINT32_MAX;

struct Move {
  int dx, dy;
  double length;
};
constexpr std::array<Move, 8> kMoves = {{{1, 0, 1.0},
                                         {-1, 0, 1.0},
                                         {0, 1, 1.0},
                                         {0, -1, 1.0},
                                         {1, 1, kSqrt2},
                                         {1, -1, kSqrt2},
                                         {-1, 1, kSqrt2},
                                         {-1, -1, kSqrt2}}};

bool passable(const GridMap<float>& cost, const CellIndex& c) {
  return cost.limits().contains(c) && std::isfinite(cost.at(c));
}

/// Smallest finite cost (the A* heuristic's per-metre factor); throws for NaN or negative.
double check_costs(const GridMap<float>& cost) {
  double lowest = kInf;
  for (const float c : cost.data()) {
    if (std::isnan(c) || c < 0.0f) {
      throw std::invalid_argument("grid planner: costs must be >= 0 or +inf (found NaN/negative)");
    }
    if (std::isfinite(c)) lowest = std::min(lowest, double(c));
  }
  return lowest;
}

/// Cost of stepping from a by move m, or +inf when the step is not allowed.
double step_cost(const GridMap<float>& cost, const CellIndex& a, const Move& m) {
  const CellIndex b{a.x + m.dx, a.y + m.dy};
  if (!passable(cost, b)) return kInf;
  if (m.dx != 0 && m.dy != 0 &&
      (!passable(cost, {a.x + m.dx, a.y}) || !passable(cost, {a.x, a.y + m.dy}))) {
    return kInf;
  }
  return cost.limits().resolution_m() * m.length * 0.5 * (double(cost.at(a)) + cost.at(b));
}

double octile(const CellIndex& a, const CellIndex& b) {
  const double dx = std::abs(a.x - b.x);
  const double dy = std::abs(a.y - b.y);
  return std::max(dx, dy) + (kSqrt2 - 1.0) * std::min(dx, dy);
}

using QueueEntry = std::pair<double, std::size_t>;
using MinQueue = std::priority_queue<QueueEntry, std::vector<QueueEntry>, std::greater<>>;

/// Best-first search from start; heuristic(c) = 0 gives Dijkstra. Stops when `goal` (if any)
/// is settled. Fills g (cost from start) and parent (linear index, or kNoParent).
template <typename Heuristic>
void best_first(const GridMap<float>& cost, const CellIndex& start,
                const std::optional<CellIndex>& goal, Heuristic&& heuristic,
                std::vector<double>& g, std::vector<std::uint32_t>& parent) {
  const MapLimits& limits = cost.limits();
  g.assign(limits.cell_count(), kInf);
  parent.assign(limits.cell_count(), kNoParent);
  std::vector<std::uint8_t> closed(limits.cell_count(), 0);
  MinQueue open;
  g[limits.linear(start)] = 0.0;
  open.push({heuristic(start), limits.linear(start)});
  const std::size_t goal_index = goal ? limits.linear(*goal) : SIZE_MAX;
  while (!open.empty()) {
    const std::size_t i = open.top().second;
    open.pop();
    if (closed[i]) continue;
    closed[i] = 1;
    if (i == goal_index) return;
    const CellIndex a = limits.unlinear(i);
    for (const Move& m : kMoves) {
      const double step = step_cost(cost, a, m);
      if (step == kInf) continue;
      const CellIndex b{a.x + m.dx, a.y + m.dy};
      const std::size_t j = limits.linear(b);
      const double candidate = g[i] + step;
      if (closed[j] || candidate >= g[j]) continue;
      g[j] = candidate;
      parent[j] = static_cast<std::uint32_t>(i);
      open.push({candidate + heuristic(b), j});
    }
  }
}

/// Linear indices are stored in 32 bits.
void check_size(const GridMap<float>& cost) {
  if (cost.limits().cell_count() >= kNoParent) {
    throw std::invalid_argument("grid planner: grid has too many cells");
  }
}

}  // namespace

std::optional<std::vector<CellIndex>> plan_path(const GridMap<float>& cost, CellIndex start,
                                                CellIndex goal) {
  check_size(cost);
  const double lowest = check_costs(cost);
  if (!passable(cost, start) || !passable(cost, goal)) return std::nullopt;
  const double scale = cost.limits().resolution_m() * lowest;
  std::vector<double> g;
  std::vector<std::uint32_t> parent;
  best_first(
      cost, start, goal, [&](const CellIndex& c) { return scale * octile(c, goal); }, g, parent);
  const MapLimits& limits = cost.limits();
  if (g[limits.linear(goal)] == kInf) return std::nullopt;
  std::vector<CellIndex> path;
  for (std::size_t i = limits.linear(goal); i != kNoParent; i = parent[i]) {
    path.push_back(limits.unlinear(i));
  }
  std::reverse(path.begin(), path.end());
  return path;
}

GridMap<float> travel_cost_from(const GridMap<float>& cost, CellIndex start) {
  check_size(cost);
  check_costs(cost);
  GridMap<float> out(cost.limits(), std::numeric_limits<float>::infinity());
  if (!passable(cost, start)) return out;
  std::vector<double> g;
  std::vector<std::uint32_t> parent;
  best_first(cost, start, std::nullopt, [](const CellIndex&) { return 0.0; }, g, parent);
  for (std::size_t i = 0; i < g.size(); ++i) out.data()[i] = static_cast<float>(g[i]);
  return out;
}

double path_cost_m(const GridMap<float>& cost, const std::vector<CellIndex>& path) {
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const int dx = path[k + 1].x - path[k].x;
    const int dy = path[k + 1].y - path[k].y;
    if (std::abs(dx) > 1 || std::abs(dy) > 1 || (dx == 0 && dy == 0)) return kInf;
    total += step_cost(cost, path[k], {dx, dy, dx != 0 && dy != 0 ? kSqrt2 : 1.0});
  }
  if (path.size() == 1 && !passable(cost, path[0])) return kInf;
  return total;
}

}  // namespace rfidslam::world
