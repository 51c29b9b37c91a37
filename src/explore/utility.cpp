// Frontier utility from other robots' frontier cells and visited locations.
#include "rfidslam/explore/utility.hpp"

#include <algorithm>
#include <array>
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
  if (!(explored_penalty >= 0.0) || !std::isfinite(explored_penalty)) bad += " explored_penalty";
  if (!bad.empty()) throw ConfigError("UtilityConfig: invalid" + bad);
}

namespace {

struct VariantName {
  UtilityVariant variant;
  std::string_view name;
};
constexpr std::array<VariantName, 7> kVariantNames{{
    {UtilityVariant::kDefault, "default"},
    {UtilityVariant::kSaturate, "saturate"},
    {UtilityVariant::kOpenIgnoresPast, "open_ignores_past"},
    {UtilityVariant::kUnseenOnly, "unseen_only"},
    {UtilityVariant::kLineOfSight, "line_of_sight"},
    {UtilityVariant::kCountPlaceOnce, "count_place_once"},
    {UtilityVariant::kSkipOwnPlaces, "skip_own_places"},
}};

}  // namespace

std::string_view to_string(UtilityVariant variant) {
  for (const VariantName& v : kVariantNames) {
    if (v.variant == variant) return v.name;
  }
  return "?";
}

UtilityVariant parse_utility_variant(std::string_view name) {
  for (const VariantName& v : kVariantNames) {
    if (v.name == name) return v.variant;
  }
  std::string known;
  for (const VariantName& v : kVariantNames) {
    known += (known.empty() ? "" : ", ") + std::string(v.name);
  }
  throw ConfigError("UtilityConfig: unknown variant '" + std::string(name) + "' (" + known + ")");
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

/// P: the weights of the other robots' visits within radius of f that `keep` accepts, summed
/// in the memory's order.
template <typename Keep>
double summed_visits(const Vec2& f, double t_s, const RobotMemory& memory, double radius,
                     double tau_s, Keep&& keep) {
  double sum = 0.0;
  memory.for_each_other_visited(f, radius, [&](const VisitedLocation& l) {
    if (keep(l)) sum += visited_weight((l.position - f).norm(), t_s - l.t_s, radius, tau_s);
  });
  return sum;
}

/// kCountPlaceOnce: the entries of one bucket come one after another (same centre); the
/// heaviest of them is added when the next bucket begins (and after the last).
double summed_places(const Vec2& f, double t_s, const RobotMemory& memory, double radius,
                     double tau_s) {
  double sum = 0.0;
  Vec2 bucket = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  double heaviest = 0.0;
  memory.for_each_other_visited(f, radius, [&](const VisitedLocation& l) {
    const double w = visited_weight((l.position - f).norm(), t_s - l.t_s, radius, tau_s);
    if (l.position == bucket) {
      heaviest = std::max(heaviest, w);
    } else {
      sum += heaviest;
      bucket = l.position;
      heaviest = w;
    }
  });
  return sum + heaviest;
}

/// P in the form of config.variant (k: k(f), for kOpenIgnoresPast).
double visit_penalty_sum(const Vec2& f, double t_s, double k, const RobotMemory& memory,
                         const UtilityConfig& config, double radius,
                         const mapping::OccupancyGrid* own_map) {
  const double tau = config.tau_s;
  const auto every = [](const VisitedLocation&) { return true; };
  switch (config.variant) {
    case UtilityVariant::kDefault:
      break;
    case UtilityVariant::kSaturate:
      return 1.0 - std::exp(-summed_visits(f, t_s, memory, radius, tau, every));
    case UtilityVariant::kOpenIgnoresPast:
      if (k <= 0.0) break;
      return summed_visits(f, t_s, memory, radius, tau,
                           [&](const VisitedLocation& l) { return l.t_s > t_s; });
    case UtilityVariant::kUnseenOnly:
      if (own_map == nullptr) break;
      return summed_visits(f, t_s, memory, radius, tau, [&](const VisitedLocation& l) {
        return !own_map->is_known(own_map->limits().cell_of(l.position));
      });
    case UtilityVariant::kLineOfSight:
      if (own_map == nullptr) break;
      return summed_visits(f, t_s, memory, radius, tau, [&](const VisitedLocation& l) {
        return in_sight(*own_map, l.position, f);
      });
    case UtilityVariant::kCountPlaceOnce:
      return summed_places(f, t_s, memory, radius, tau);
    case UtilityVariant::kSkipOwnPlaces:
      return summed_visits(f, t_s, memory, radius, tau, [&](const VisitedLocation& l) {
        return !memory.self_visited(l.position, t_s);
      });
  }
  return summed_visits(f, t_s, memory, radius, tau, every);  // the default: no tests per entry
}

}  // namespace

UtilityTerms frontier_utility_terms(const Vec2& f, double t_s, const RobotMemory& memory,
                                    const UtilityConfig& config,
                                    const mapping::OccupancyGrid* own_map) {
  const double k = memory.near_other_frontier(f, config.k_radius_m) ? 1.0 : 0.0;  // Eq. 8
  const double step = own_map != nullptr ? own_map->limits().resolution_m() : 0.2;
  const double explored = memory.explored_around(f, step) ? config.explored_penalty : 0.0;
  if (config.gamma == 0.0) return {k, explored};
  const double eps = memory.config().epsilon_m;
  const double radius = config.visit_radius_m > 0.0 ? std::min(config.visit_radius_m, eps) : eps;
  const double sum = visit_penalty_sum(f, t_s, k, memory, config, radius, own_map);
  return {k, config.gamma * sum + explored};  // Eq. 7: U = k - gamma * P
}

double frontier_utility(const Vec2& f, double t_s, const RobotMemory& memory,
                        const UtilityConfig& config, const mapping::OccupancyGrid* own_map) {
  return frontier_utility_terms(f, t_s, memory, config, own_map).value();
}

}  // namespace rfidslam::explore
