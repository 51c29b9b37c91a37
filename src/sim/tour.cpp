// Random and coverage tours planned with the world's A*.
#include "rfidslam/sim/tour.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/world/grid_planner.hpp"
#include "rfidslam/world/queries.hpp"

namespace rfidslam::sim {

namespace {

constexpr int kMaxGoalTries = 200;
constexpr int kCoverageStride = 4;
constexpr double kVorstShortestM = 68.0;
constexpr double kVorstLongestM = 295.0;
constexpr int kVorstTours = 13;
// Wander: the path's direction at a waypoint is the chord from kWanderTangentM before to
// kWanderTangentM after it (smooths the A* grid's zigzag; a shorter chord, as at a U-turn, keeps
// the previous normal); a blocked offset shrinks in kWanderClipSteps steps towards the path.
constexpr double kWanderTangentM = 0.6;
constexpr int kWanderClipSteps = 10;

void require_positive(double v, const std::string& field) {
  if (!(v > 0.0) || !std::isfinite(v)) throw ConfigError(field + ": must be positive and finite");
}

// Waypoints every `spacing` along a cell path (the last cell always included).
std::vector<Vec2> thin_path(const MapLimits& limits,
                            const std::vector<CellIndex>& cells,
                            double spacing) {
  std::vector<Vec2> out;
  double since = 0.0;
  for (std::size_t i = 1; i < cells.size(); ++i) {
    since += (limits.center_of(cells[i]) - limits.center_of(cells[i - 1])).norm();
    if (since >= spacing || i + 1 == cells.size()) {
      out.push_back(limits.center_of(cells[i]));
      since = 0.0;
    }
  }
  return out;
}

// Cuts the path so that its length from `start` is at most length_m.
void cut_to_length(const Vec2& start, std::vector<Vec2>& waypoints, double length_m) {
  double total = 0.0;
  Vec2 prev = start;
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const double step = (waypoints[i] - prev).norm();
    if (total + step > length_m) {
      const double keep = (length_m - total) / step;
      waypoints[i] = prev + keep * (waypoints[i] - prev);
      waypoints.resize(i + 1);
      return;
    }
    total += step;
    prev = waypoints[i];
  }
}

bool passable(const GridMap<float>& cost, const CellIndex& c) {
  return cost.limits().contains(c) && std::isfinite(cost.at(c));
}

// Cells reachable from `seed` with the planner's moves (8-connected, no corner cutting).
std::vector<std::size_t> flood_region(const GridMap<float>& cost,
                                      std::size_t seed,
                                      std::vector<std::uint8_t>& seen) {
  const MapLimits& limits = cost.limits();
  std::vector<std::size_t> region{seed};
  seen[seed] = 1;
  for (std::size_t head = 0; head < region.size(); ++head) {
    const CellIndex c = limits.unlinear(region[head]);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const CellIndex n{c.x + dx, c.y + dy};
        if ((dx == 0 && dy == 0) || !passable(cost, n)) continue;
        if (dx != 0 && dy != 0 &&
            (!passable(cost, {c.x + dx, c.y}) || !passable(cost, {c.x, c.y + dy}))) {
          continue;
        }
        const std::size_t k = limits.linear(n);
        if (seen[k]) continue;
        seen[k] = 1;
        region.push_back(k);
      }
    }
  }
  return region;
}

// Whether every cell the segment a-b passes through is passable (Amanatides-Woo walk).
bool segment_passable(const GridMap<float>& cost, const Vec2& a, const Vec2& b) {
  const MapLimits& limits = cost.limits();
  CellIndex c = limits.cell_of(a);
  const CellIndex last = limits.cell_of(b);
  const Vec2 d = b - a;
  const int step_x = d.x() > 0 ? 1 : -1;
  const int step_y = d.y() > 0 ? 1 : -1;
  const double res = limits.resolution_m();
  const Vec2 corner = limits.corner_of(c);
  // Parameter t in [0, 1] along a-b at the next x / y cell boundary, and per cell.
  const double inf = std::numeric_limits<double>::infinity();
  double next_x = d.x() == 0.0 ? inf : ((corner.x() + (step_x > 0 ? res : 0.0)) - a.x()) / d.x();
  double next_y = d.y() == 0.0 ? inf : ((corner.y() + (step_y > 0 ? res : 0.0)) - a.y()) / d.y();
  const double delta_x = d.x() == 0.0 ? inf : res / std::abs(d.x());
  const double delta_y = d.y() == 0.0 ? inf : res / std::abs(d.y());
  while (true) {
    if (!passable(cost, c)) return false;
    if (c.x == last.x && c.y == last.y) return true;
    if (next_x < next_y) {
      if (next_x > 1.0) return true;
      c.x += step_x;
      next_x += delta_x;
    } else {
      if (next_y > 1.0) return true;
      c.y += step_y;
      next_y += delta_y;
    }
  }
}

double heading_to(const Vec2& from, const std::vector<Vec2>& waypoints) {
  for (const Vec2& w : waypoints) {
    const Vec2 d = w - from;
    if (d.norm() > 0.3) return std::atan2(d.y(), d.x());
  }
  return 0.0;
}

}  // namespace

void PlannerConfig::validate() const {
  require_positive(clearance_m, "planner.clearance_m");
  if (!(comfort_m >= 0.0)) throw ConfigError("planner.comfort_m: must be >= 0");
  if (!(near_wall_cost >= 0.0)) throw ConfigError("planner.near_wall_cost: must be >= 0");
  require_positive(waypoint_spacing_m, "planner.waypoint_spacing_m");
}

void WanderConfig::validate() const {
  if (!(sigma_m >= 0.0) || !std::isfinite(sigma_m)) {
    throw ConfigError("wander.sigma_m: must be >= 0 and finite");
  }
  require_positive(correlation_m, "wander.correlation_m");
}

void TourConfig::validate() const {
  require_positive(length_m, "tour.length_m");
  if (!(min_leg_m >= 0.0)) throw ConfigError("tour.min_leg_m: must be >= 0");
  planner.validate();
}

void CoverageConfig::validate() const {
  require_positive(sensor_radius_m, "coverage.sensor_radius_m");
  if (!(covered_share > 0.0 && covered_share <= 1.0)) {
    throw ConfigError("coverage.covered_share: must be in (0, 1]");
  }
  require_positive(max_length_m, "coverage.max_length_m");
  planner.validate();
}

TourPlanner::TourPlanner(const world::World& world, const PlannerConfig& config) : config_(config) {
  config.validate();
  cost_ = world::traversal_cost(world, {.robot_radius_m = config.clearance_m,
                                        .comfort_m = config.comfort_m,
                                        .near_wall_cost = config.near_wall_cost});
  const MapLimits& limits = cost_.limits();
  std::vector<std::uint8_t> seen(limits.cell_count(), 0);
  std::vector<std::size_t> best;
  for (std::size_t i = 0; i < limits.cell_count(); ++i) {
    if (seen[i] || !passable(cost_, limits.unlinear(i))) continue;
    std::vector<std::size_t> region = flood_region(cost_, i, seen);
    if (region.size() > best.size()) best = std::move(region);
  }
  if (best.empty()) throw std::invalid_argument("TourPlanner: no drivable cell with the clearance");
  for (const std::size_t i : best) reachable_.push_back(limits.center_of(limits.unlinear(i)));
  // Coverage bookkeeping on a coarser lattice (every kCoverageStride-th cell in x and y).
  for (const std::size_t i : best) {
    const CellIndex c = limits.unlinear(i);
    if (c.x % kCoverageStride == 0 && c.y % kCoverageStride == 0) {
      coverage_points_.push_back(limits.center_of(c));
    }
  }
}

Vec2 TourPlanner::random_point(Rng& rng) const {
  std::uniform_int_distribution<std::size_t> pick(0, reachable_.size() - 1);
  return reachable_[pick(rng)];
}

std::vector<Vec2> TourPlanner::plan(const Vec2& a, const Vec2& b) const {
  const MapLimits& limits = cost_.limits();
  const auto cells = world::plan_path(cost_, limits.cell_of(a), limits.cell_of(b));
  if (!cells) return {};
  return thin_path(limits, *cells, config_.waypoint_spacing_m);
}

Tour TourPlanner::random_tour(const TourConfig& config, Rng& rng, const Vec2* start) const {
  config.validate();
  Tour tour;
  const Vec2 from = start ? *start : random_point(rng);
  Vec2 at = from;
  while (tour.length_m < config.length_m) {
    std::vector<Vec2> leg;
    for (int attempt = 0; attempt < kMaxGoalTries && leg.empty(); ++attempt) {
      const Vec2 goal = random_point(rng);
      if ((goal - at).norm() < config.min_leg_m && attempt + 1 < kMaxGoalTries) continue;
      leg = plan(at, goal);
    }
    if (leg.empty()) break;  // nothing reachable from here
    tour.length_m += path_length_m(at, leg);
    tour.waypoints.insert(tour.waypoints.end(), leg.begin(), leg.end());
    at = leg.back();
  }
  cut_to_length(from, tour.waypoints, config.length_m);
  tour.length_m = path_length_m(from, tour.waypoints);
  tour.start = Pose2(from, heading_to(from, tour.waypoints));
  return tour;
}

bool TourPlanner::drivable(const Vec2& p) const {
  return passable(cost_, cost_.limits().cell_of(p));
}

Tour TourPlanner::wander(const Tour& tour, const WanderConfig& config, Rng& rng) const {
  config.validate();
  if (config.sigma_m == 0.0 || tour.waypoints.empty()) return tour;
  std::vector<Vec2> path{tour.start.translation()};
  path.insert(path.end(), tour.waypoints.begin(), tour.waypoints.end());
  std::vector<double> s(path.size(), 0.0);
  for (std::size_t k = 1; k < path.size(); ++k) s[k] = s[k - 1] + (path[k] - path[k - 1]).norm();
  // Second-order Gauss-Markov process (offset o, its slope do/ds), sampled exactly between
  // waypoints: x_k = Phi(ds) x_{k-1} + w, w ~ N(0, P - Phi P Phi^T), P the stationary covariance
  // diag(sigma^2, (sigma / l)^2).
  const double rate = 1.0 / config.correlation_m;
  const double var_offset = config.sigma_m * config.sigma_m;
  const double var_slope = var_offset * rate * rate;
  std::normal_distribution<double> unit(0.0, 1.0);
  double offset = config.sigma_m * unit(rng);  // stationary from the start
  double slope = config.sigma_m * rate * unit(rng);
  Vec2 normal(-std::sin(tour.start.yaw()), std::cos(tour.start.yaw()));
  std::vector<Vec2> out;
  std::size_t back = 0;
  std::size_t ahead = 0;
  for (std::size_t k = 0; k < path.size(); ++k) {
    const double ds = k > 0 ? s[k] - s[k - 1] : 0.0;
    if (ds > 0.0) {
      const double e = std::exp(-rate * ds);
      const double p00 = e * (1.0 + rate * ds), p01 = e * ds;
      const double p10 = -e * rate * rate * ds, p11 = e * (1.0 - rate * ds);
      const double q00 = var_offset - (p00 * p00 * var_offset + p01 * p01 * var_slope);
      const double q01 = -(p00 * p10 * var_offset + p01 * p11 * var_slope);
      const double q11 = var_slope - (p10 * p10 * var_offset + p11 * p11 * var_slope);
      const double l00 = std::sqrt(std::max(q00, 0.0));
      const double l10 = l00 > 0.0 ? q01 / l00 : 0.0;
      const double l11 = std::sqrt(std::max(q11 - l10 * l10, 0.0));
      const double n0 = unit(rng);
      const double n1 = unit(rng);
      const double o = p00 * offset + p01 * slope + l00 * n0;
      slope = p10 * offset + p11 * slope + l10 * n0 + l11 * n1;
      offset = o;
    }
    while (s[k] - s[back] > kWanderTangentM) ++back;
    while (ahead + 1 < path.size() && s[ahead] - s[k] < kWanderTangentM) ++ahead;
    const Vec2 chord = path[ahead] - path[back];
    if (chord.norm() >= kWanderTangentM) normal = Vec2(-chord.y(), chord.x()) / chord.norm();
    // The driver's intended offset continues unclipped; the walls clip only where it lands.
    bool placed = false;
    for (int i = 0; i <= kWanderClipSteps && !placed; ++i) {
      const Vec2 q = path[k] + (offset * (kWanderClipSteps - i) / kWanderClipSteps) * normal;
      if (drivable(q) && (out.empty() || segment_passable(cost_, out.back(), q))) {
        out.push_back(q);
        placed = true;
      }
    }
    if (!placed) {
      // Not even the planned point is reachable in a straight line from the previous one (an
      // offset round the inside of a corner of non-convex free space): back to the planned
      // path here and as far back as that takes.
      std::size_t m = k;
      while (m > 0 && out[m - 1] != path[m - 1] && !segment_passable(cost_, out[m - 1], path[m])) {
        --m;
        out[m] = path[m];
      }
      out.push_back(path[k]);
    }
  }
  Tour result;
  result.waypoints.assign(out.begin() + 1, out.end());
  result.start = Pose2(out.front(), heading_to(out.front(), result.waypoints));
  result.length_m = path_length_m(out.front(), result.waypoints);
  return result;
}

Tour TourPlanner::coverage_tour(const CoverageConfig& config, const Vec2& start) const {
  config.validate();
  Tour tour;
  std::vector<std::uint8_t> covered(coverage_points_.size(), 0);
  std::size_t covered_count = 0;
  const double r2 = config.sensor_radius_m * config.sensor_radius_m;
  auto cover_around = [&](const Vec2& p) {
    for (std::size_t i = 0; i < coverage_points_.size(); ++i) {
      if (!covered[i] && (coverage_points_[i] - p).squaredNorm() <= r2) {
        covered[i] = 1;
        ++covered_count;
      }
    }
  };
  Vec2 at = start;
  cover_around(at);
  while (static_cast<double>(covered_count) <
             config.covered_share * static_cast<double>(coverage_points_.size()) &&
         tour.length_m < config.max_length_m) {
    // Nearest uncovered place (straight line), then the planned way there.
    std::size_t best = coverage_points_.size();
    double best_d2 = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < coverage_points_.size(); ++i) {
      const double d2 = (coverage_points_[i] - at).squaredNorm();
      if (!covered[i] && d2 < best_d2) {
        best_d2 = d2;
        best = i;
      }
    }
    const std::vector<Vec2> leg = plan(at, coverage_points_[best]);
    if (leg.empty()) {
      covered[best] = 1;  // unreachable from here after all: give it up
      ++covered_count;
      continue;
    }
    for (std::size_t k = 0; k < leg.size(); k += 5) cover_around(leg[k]);
    cover_around(leg.back());
    tour.length_m += path_length_m(at, leg);
    tour.waypoints.insert(tour.waypoints.end(), leg.begin(), leg.end());
    at = leg.back();
  }
  tour.start = Pose2(start, heading_to(start, tour.waypoints));
  return tour;
}

double path_length_m(const Vec2& start, const std::vector<Vec2>& waypoints) {
  double length = 0.0;
  Vec2 prev = start;
  for (const Vec2& w : waypoints) {
    length += (w - prev).norm();
    prev = w;
  }
  return length;
}

world::FloorPlanConfig vorst_floor_plan(std::uint64_t seed) {
  world::FloorPlanConfig c;
  c.free_area_m2 = 195.0;
  c.shelves = true;
  c.seed = seed;
  c.placement.slip.area_share = 0.0;
  c.placement.obstacles.per_100m2 = 0.0;
  return c;
}

std::vector<Tour> vorst_tours(const world::World& world,
                              std::uint64_t seed,
                              const PlannerConfig& planner,
                              const WanderConfig& wander) {
  wander.validate();
  const TourPlanner tours(world, planner);
  std::vector<Tour> out;
  for (int i = 0; i < kVorstTours; ++i) {
    TourConfig config;
    config.planner = planner;
    config.length_m = kVorstShortestM + (kVorstLongestM - kVorstShortestM) * i / (kVorstTours - 1);
    Rng rng = make_rng(derive_seed(seed, static_cast<std::uint64_t>(i)), "vorst_tour");
    const Tour planned = tours.random_tour(config, rng);
    Rng wander_rng = make_rng(derive_seed(seed, static_cast<std::uint64_t>(i)), "vorst_wander");
    out.push_back(tours.wander(planned, wander, wander_rng));
  }
  return out;
}

}  // namespace rfidslam::sim
