// Frontier utility from other robots' frontier cells and visited locations.
#include "rfidslam/explore/utility.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "rfidslam/core/errors.hpp"

namespace rfidslam::explore {

void UtilityConfig::validate() const {
  std::string bad;
  if (!(gamma >= 0.0) || !std::isfinite(gamma)) bad += " gamma";
  if (!(tau_s > 0.0)) bad += " tau_s";
  if (!(k_radius_m >= 0.0) || !std::isfinite(k_radius_m)) bad += " k_radius_m";
  if (!(visit_radius_m >= 0.0) || !std::isfinite(visit_radius_m)) bad += " visit_radius_m";
  if (!bad.empty()) throw ConfigError("UtilityConfig: invalid" + bad);
}

double visited_weight(double distance_m, double age_s, double epsilon_m, double tau_s) {
  if (!(distance_m < epsilon_m)) return 0.0;
  return (1.0 - distance_m / epsilon_m) * std::exp(-std::max(age_s, 0.0) / tau_s);
}

namespace {

/// True when the line from a to b crosses no occupied cell of `map` other than a's own cell
/// (a bucket centre may fall on a wall cell); sampled every half cell.
bool in_sight(const mapping::OccupancyGrid& map, const Vec2& a, const Vec2& b) {
  const MapLimits& limits = map.limits();
  const CellIndex first = limits.cell_of(a);
  const double length = (b - a).norm();
  const int n = static_cast<int>(std::ceil(length / (0.5 * limits.resolution_m())));
  CellIndex previous = first;
  for (int i = 1; i <= n; ++i) {
    const CellIndex c = limits.cell_of(a + (b - a) * (static_cast<double>(i) / n));
    if (c == previous) continue;
    previous = c;
    if (map.state(c) == mapping::CellState::kOccupied) return false;
  }
  return true;
}

}  // namespace

UtilityTerms frontier_utility_terms(const Vec2& f, double t_s, const RobotMemory& memory,
                                    const UtilityConfig& config,
                                    const mapping::OccupancyGrid* own_map) {
  const double k = memory.near_other_frontier(f, config.k_radius_m) ? 1.0 : 0.0;  // Eq. 8
  if (config.gamma == 0.0) return {k, 0.0};
  const double eps = memory.config().epsilon_m;
  const double radius = config.visit_radius_m > 0.0 ? std::min(config.visit_radius_m, eps) : eps;
  const bool only_planned = config.open_ignores_past && k > 0.0;
  double penalty = 0.0;
  // count_place_once: the entries of one bucket come one after another (same centre); the
  // heaviest of them is added when the next bucket begins (and after the last).
  Vec2 bucket = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  double heaviest = 0.0;
  const auto add = [&](const VisitedLocation& l) {
    if (only_planned && l.t_s <= t_s) return;
    if (config.skip_own_places && memory.self_visited(l.position, t_s)) return;
    const double w = visited_weight((l.position - f).norm(), t_s - l.t_s, radius, config.tau_s);
    if (!config.count_place_once) {
      penalty += w;
    } else if (l.position == bucket) {
      heaviest = std::max(heaviest, w);
    } else {
      penalty += heaviest;
      bucket = l.position;
      heaviest = w;
    }
  };
  const bool ask_map = own_map != nullptr && (config.unseen_only || config.line_of_sight);
  if (!ask_map) {
    memory.for_each_other_visited(f, radius, add);  // the default: no map lookups per entry
  } else {
    memory.for_each_other_visited(f, radius, [&](const VisitedLocation& l) {
      if (config.unseen_only && own_map->is_known(own_map->limits().cell_of(l.position))) return;
      if (config.line_of_sight && !in_sight(*own_map, l.position, f)) return;
      add(l);
    });
  }
  penalty += heaviest;  // the last bucket of count_place_once (0 otherwise)
  if (config.saturate) penalty = 1.0 - std::exp(-penalty);
  return {k, config.gamma * penalty};  // Eq. 7: U = k - gamma * penalty
}

double frontier_utility(const Vec2& f, double t_s, const RobotMemory& memory,
                        const UtilityConfig& config, const mapping::OccupancyGrid* own_map) {
  return frontier_utility_terms(f, t_s, memory, config, own_map).value();
}

}  // namespace rfidslam::explore
