// One robot's map, frontiers, planning costs and target selection.
#include "rfidslam/explore/robot_explorer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <queue>

#include "rfidslam/explore/utility.hpp"

namespace rfidslam::explore {
namespace {

using mapping::CellState;

constexpr float kBlocked = std::numeric_limits<float>::infinity();
constexpr double kInfDistance = std::numeric_limits<double>::infinity();

/// Row-major order of cells: a deterministic tie-break.
bool map_order(const CellIndex& a, const CellIndex& b) {
  return a.y < b.y || (a.y == b.y && a.x < b.x);
}
constexpr std::array<CellIndex, 8> kNeighbours8{
    {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1}}};
/// How far ahead the path shortcut looks [waypoints].
constexpr std::size_t kShortcutLookahead = 40;

std::vector<CellIndex> disk_offsets(double radius_m, double resolution_m) {
  const int r = static_cast<int>(std::ceil(radius_m / resolution_m));
  std::vector<CellIndex> offsets;
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      if (std::hypot(dx, dy) * resolution_m <= radius_m) offsets.push_back({dx, dy});
    }
  }
  return offsets;
}

constexpr double kSqrt2 = 1.4142135623730951;

}  // namespace

RobotExplorer::RobotExplorer(RobotId id, const MapLimits& limits, const ExploreConfig& config)
    : id_(id),
      config_(config),
      // The exploration's simulated laser has no dropouts; its maps keep clearing along
      // no-return beams as in the kleiner-fig3c sweeps measured so far.
      map_(limits, mapping::OccupancyGridConfig{.max_range_clear_m = config.laser_range_m,
                                                .no_return_stops_at_occupied = false}),
      frontiers_(limits),
      inflation_(limits, 0),
      flags_(limits, 0),
      blacklisted_(limits, 0),
      cost_(limits, kBlocked),
      disk_(disk_offsets(config.robot_radius_m, limits.resolution_m())),
      memory_(id, limits, config.memory),
      travel_(limits.cell_count(), kInfDistance),
      near_start_(limits, 0) {
  config_.validate();
}

bool RobotExplorer::blocking(const CellIndex& cell) const {
  return map_.limits().contains(cell) &&
         (map_.state(cell) == CellState::kOccupied || (flags_.at(cell) & kBumped));
}

void RobotExplorer::refresh_cost(const CellIndex& cell) {
  // Blocked: not known free, or bumped, or between blocking cells on opposite sides within the
  // robot radius (a gap narrower than the footprint). Blocking cells on one side only: the soft
  // inflation multiplier (a wall or door jamb the robot may pass close to). Else 1.
  float cost = kBlocked;
  if (map_.state(cell) == CellState::kFree && !(flags_.at(cell) & kBumped)) {
    cost = inflation_.at(cell) == 0 ? 1.0f : static_cast<float>(config_.inflated_cost);
    if (inflation_.at(cell) >= 2) {
      for (std::size_t i = 0; i < disk_.size() && std::isfinite(cost); ++i) {
        const CellIndex& a = disk_[i];
        if (!blocking({cell.x + a.x, cell.y + a.y})) continue;
        for (std::size_t j = i + 1; j < disk_.size(); ++j) {
          const CellIndex& b = disk_[j];
          if (a.x * b.x + a.y * b.y < 0 && blocking({cell.x + b.x, cell.y + b.y})) {
            cost = kBlocked;
            break;
          }
        }
      }
    }
  }
  // A cell the robot drove through is drivable: it may cost more, but never blocks the way
  // back out (bumped cells stay blocked: the robot learnt there is something).
  if (!std::isfinite(cost) && (flags_.at(cell) & kDriven) && !(flags_.at(cell) & kBumped)) {
    cost = static_cast<float>(std::isfinite(config_.inflated_cost) ? config_.inflated_cost : 5.0);
  }
  cost_.at(cell) = cost;
}

void RobotExplorer::apply_changes(const std::vector<CellIndex>& changed) {
  frontiers_.update(map_, changed);
  for (const CellIndex& cell : changed) {
    change_log_.push_back(cell);
    // inflation_ counts the blocking cells around each cell; whether a cell's own contribution
    // is in the counts is kept in flags_ (kCounted).
    std::uint8_t& flags = flags_.at(cell);
    const bool blocking = map_.state(cell) == CellState::kOccupied || (flags & kBumped);
    const bool counted = (flags & kCounted) != 0;
    if (blocking != counted) {
      flags = static_cast<std::uint8_t>(blocking ? (flags | kCounted) : (flags & ~kCounted));
      for (const CellIndex& d : disk_) {
        const CellIndex n{cell.x + d.x, cell.y + d.y};
        if (!inflation_.limits().contains(n)) continue;
        inflation_.at(n) = static_cast<std::uint16_t>(inflation_.at(n) + (blocking ? 1 : -1));
        refresh_cost(n);
      }
    }
    refresh_cost(cell);
  }
}

std::vector<CellIndex> RobotExplorer::insert_scan(const Pose2& T_world_laser,
                                                  const LaserScan& scan) {
  std::vector<CellIndex> changed = map_.insert_scan(T_world_laser, scan);
  apply_changes(changed);
  return changed;
}

bool RobotExplorer::mark_blocked(const Vec2& p) {
  const CellIndex cell = map_.limits().cell_of(p);
  if (!map_.limits().contains(cell) || (flags_.at(cell) & kBumped)) return false;
  flags_.at(cell) |= kBumped;
  apply_changes({cell});
  return true;
}

void RobotExplorer::mark_driven(const Vec2& a, const Vec2& b) {
  const MapLimits& limits = map_.limits();
  const double step = 0.25 * limits.resolution_m();
  const double length = (b - a).norm();
  const int n = static_cast<int>(std::ceil(length / step));
  CellIndex previous = limits.cell_of(a);
  auto mark = [&](const CellIndex& c) {
    if (!limits.contains(c) || (flags_.at(c) & kDriven)) return;
    flags_.at(c) |= kDriven;
    refresh_cost(c);
  };
  mark(previous);
  for (int i = 1; i <= n; ++i) {
    const CellIndex c = limits.cell_of(a + (b - a) * (static_cast<double>(i) / n));
    if (c == previous) continue;
    // A diagonal step passes within step of the corner between the two cells: mark the corner
    // cells that are not occupied too, so that the planner's no-corner-cutting rule holds.
    if (c.x != previous.x && c.y != previous.y) {
      for (const CellIndex& corner : {CellIndex{c.x, previous.y}, CellIndex{previous.x, c.y}}) {
        if (limits.contains(corner) && map_.state(corner) != CellState::kOccupied) mark(corner);
      }
    }
    mark(c);
    previous = c;
  }
}

std::size_t RobotExplorer::merge_cells(const mapping::OccupancyGrid& other,
                                       const std::vector<CellIndex>& cells) {
  std::vector<CellIndex> changed;
  for (const CellIndex& cell : cells) {
    if (map_.is_known(cell) || !other.is_known(cell)) continue;
    if (map_.set_log_odds(cell, other.log_odds().at(cell))) changed.push_back(cell);
  }
  apply_changes(changed);
  return changed.size();
}

std::size_t RobotExplorer::merge_map(const mapping::OccupancyGrid& other) {
  std::vector<CellIndex> known;
  for (std::size_t i = 0; i < other.limits().cell_count(); ++i) {
    const CellIndex cell = other.limits().unlinear(i);
    if (other.is_known(cell)) known.push_back(cell);
  }
  return merge_cells(other, known);
}

void RobotExplorer::blacklist(const Vec2& p) {
  const CellIndex center = map_.limits().cell_of(p);
  for (const CellIndex& d : disk_offsets(config_.blacklist_radius_m, map_.limits().resolution_m())) {
    const CellIndex c{center.x + d.x, center.y + d.y};
    if (blacklisted_.limits().contains(c)) blacklisted_.at(c) = 1;
  }
}

bool RobotExplorer::is_blacklisted(const CellIndex& cell) const {
  return blacklisted_.limits().contains(cell) && blacklisted_.at(cell) != 0;
}

double RobotExplorer::cell_cost(const CellIndex& c) const {
  if (!cost_.limits().contains(c)) return kInfDistance;
  const std::size_t i = cost_.limits().linear(c);
  return near_start_.data()[i] != 0 ? 1.0 : static_cast<double>(cost_.data()[i]);
}

bool RobotExplorer::passable(const CellIndex& c) const { return std::isfinite(cell_cost(c)); }

double RobotExplorer::travel(const CellIndex& c) const {
  return map_.limits().contains(c) ? travel_[map_.limits().linear(c)] : kInfDistance;
}

std::optional<Plan> RobotExplorer::select_target(const Vec2& position, double t_s) const {
  return select(position, t_s, nullptr);
}

std::optional<Plan> RobotExplorer::select_target(const Vec2& position, double t_s,
                                                 TargetReport& report) const {
  std::vector<ScoredFrontier> scored;
  std::optional<Plan> plan = select(position, t_s, &scored);
  report = TargetReport{};
  report.reachable = scored.size();
  if (!plan) return plan;
  std::vector<CellIndex> cluster = frontier_cluster(plan->target);
  std::sort(cluster.begin(), cluster.end(), map_order);
  report.cluster_cells = cluster.size();
  for (const ScoredFrontier& f : scored) {
    if (f.cell == plan->target) report.chosen = f;
  }
  // Scored in the order the search settled them: on equal scores the cheaper one stays.
  for (const ScoredFrontier& f : scored) {
    if (f.inflated != report.chosen->inflated ||
        std::binary_search(cluster.begin(), cluster.end(), f.cell, map_order)) {
      continue;
    }
    if (!report.runner_up || f.score > report.runner_up->score) report.runner_up = f;
  }
  return plan;
}

std::vector<CellIndex> RobotExplorer::frontier_cluster(const CellIndex& cell) const {
  const MapLimits& limits = map_.limits();
  std::vector<bool> seen(limits.cell_count(), false);
  std::vector<CellIndex> cluster{cell};
  seen[limits.linear(cell)] = true;
  for (std::size_t next = 0; next < cluster.size(); ++next) {
    for (const CellIndex& m : kNeighbours8) {
      const CellIndex n{cluster[next].x + m.x, cluster[next].y + m.y};
      if (!limits.contains(n) || seen[limits.linear(n)] || !frontiers_.contains(n)) continue;
      seen[limits.linear(n)] = true;
      cluster.push_back(n);
    }
  }
  return cluster;
}

std::optional<Plan> RobotExplorer::select(const Vec2& position, double t_s,
                                          std::vector<ScoredFrontier>* scored) const {
  const MapLimits& limits = map_.limits();
  const CellIndex start = limits.cell_of(position);
  if (!limits.contains(start)) return std::nullopt;
  // The robot can always leave where it stands: within its radius the inflation is ignored
  // (cells known free and not bumped cost 1), so a bump or a wall seen late next to it cannot
  // trap it.
  std::vector<CellIndex> opened{start};
  for (const CellIndex& d : disk_) {
    const CellIndex c{start.x + d.x, start.y + d.y};
    if (limits.contains(c) && map_.state(c) == CellState::kFree && !(flags_.at(c) & kBumped)) {
      opened.push_back(c);
    }
  }
  for (const CellIndex& c : opened) near_start_.at(c) = 1;

  std::optional<Plan> plan = search(start, t_s, scored);
  for (const CellIndex& c : opened) near_start_.at(c) = 0;
  return plan;
}

std::optional<Plan> RobotExplorer::search(const CellIndex& start, double t_s,
                                          std::vector<ScoredFrontier>* scored) const {
  const MapLimits& limits = map_.limits();
  for (const std::uint32_t i : touched_) travel_[i] = kInfDistance;
  touched_.clear();
  // Dijkstra (steps of res and res * sqrt 2 times the mean cost of the two cells, no corner
  // cutting), as world::travel_cost_from, with lazy deletion from a binary heap.
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const auto start_index = static_cast<std::uint32_t>(limits.linear(start));
  travel_[start_index] = 0.0;
  touched_.push_back(start_index);
  open.push({0.0, start_index});
  const double res = limits.resolution_m();
  const double u_max = memory_.other_frontier_count() > 0 ? 1.0 : 0.0;  // U <= k <= u_max
  // Frontier cells where the footprint is clear (cost 1) come first; frontier cells next to a
  // wall (inflated) only when no clear one is reachable: chasing the fragments along walls
  // costs travel, but the last ones left must not be ignored.
  std::array<Plan, 2> best;  // [0]: clear, [1]: inflated
  std::array<double, 2> best_score{-kInfDistance, -kInfDistance};
  std::array<bool, 2> found{false, false};
  std::size_t candidates = 0;
  bool stopped = false;  // past the early stop (only when scoring every cell): nothing can win
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > travel_[i]) continue;  // stale entry
    if (!stopped && found[0] && u_max - config_.beta * d < best_score[0]) {  // nothing left can win
      if (scored == nullptr) break;
      stopped = true;
    }
    const CellIndex a = limits.unlinear(i);
    if (frontiers_.contains(a) && !is_blacklisted(a)) {
      const bool inflated = cost_.data()[i] > 1.0f;
      const std::size_t k = inflated ? 1 : 0;
      const Vec2 f_m = limits.center_of(a);
      const UtilityTerms terms =
          frontier_utility_terms(f_m, t_s, memory_, config_.utility, &map_);
      const double u = terms.value();
      const double score = u - config_.beta * d;
      if (scored != nullptr) scored->push_back({a, f_m, terms.k, terms.penalty, d, score, inflated});
      candidates += stopped ? 0 : 1;
      // Settled in order of d, so an equal score later is never cheaper; equal d: row-major.
      if (!stopped &&
          (!found[k] || score > best_score[k] ||
           (score == best_score[k] && d == best[k].cost_m && map_order(a, best[k].target)))) {
        found[k] = true;
        best_score[k] = score;
        best[k].target = a;
        best[k].target_m = f_m;
        best[k].cost_m = d;
        best[k].utility = u;
      }
    }
    const double cost_a = cell_cost(a);
    for (const CellIndex& m : kNeighbours8) {
      const CellIndex b{a.x + m.x, a.y + m.y};
      const double cost_b = cell_cost(b);
      if (!std::isfinite(cost_b)) continue;
      const bool diagonal = m.x != 0 && m.y != 0;
      if (diagonal && !(passable({a.x + m.x, a.y}) && passable({a.x, a.y + m.y}))) continue;
      const auto j = static_cast<std::uint32_t>(limits.linear(b));
      const double candidate = d + (diagonal ? kSqrt2 : 1.0) * res * 0.5 * (cost_a + cost_b);
      if (candidate >= travel_[j]) continue;
      if (!std::isfinite(travel_[j])) touched_.push_back(j);
      travel_[j] = candidate;
      open.push({candidate, j});
    }
  }
  if (!found[0] && !found[1]) return std::nullopt;
  Plan& chosen = found[0] ? best[0] : best[1];
  chosen.candidates = candidates;
  chosen.waypoints = extract_path(start, chosen.target);
  return std::move(chosen);
}

std::vector<Vec2> RobotExplorer::extract_path(const CellIndex& start,
                                              const CellIndex& goal) const {
  // Walk down the Dijkstra field from the goal: each step goes to the predecessor whose cost
  // plus the step is smallest (cells the search did not settle cost more than the goal).
  const double res = map_.limits().resolution_m();
  std::vector<CellIndex> cells{goal};
  CellIndex cur = goal;
  const std::size_t max_steps = map_.limits().cell_count();
  while (!(cur == start) && cells.size() <= max_steps) {
    CellIndex next = cur;
    double best = kInfDistance;
    for (const CellIndex& d : kNeighbours8) {
      const CellIndex n{cur.x + d.x, cur.y + d.y};
      if (!(travel(n) < travel(cur))) continue;
      const bool diagonal = d.x != 0 && d.y != 0;
      if (diagonal && !(passable({cur.x + d.x, cur.y}) && passable({cur.x, cur.y + d.y}))) {
        continue;
      }
      const double via =
          travel(n) + (diagonal ? kSqrt2 : 1.0) * res * 0.5 * (cell_cost(n) + cell_cost(cur));
      if (via < best) {
        best = via;
        next = n;
      }
    }
    if (next == cur) break;  // numerical dead end: keep what we have
    cur = next;
    cells.push_back(cur);
  }
  std::reverse(cells.begin(), cells.end());
  // Shortcut: from each kept waypoint jump to the farthest one in line of sight over cells of
  // cost 1 (never along a wall through inflated cells; a path through a door keeps its cells).
  std::vector<Vec2> waypoints{map_.limits().center_of(cells.front())};
  std::size_t i = 0;
  while (i + 1 < cells.size()) {
    std::size_t j = std::min(cells.size() - 1, i + kShortcutLookahead);
    for (; j > i + 1; --j) {
      const auto line = mapping::cells_on_segment(map_.limits(), map_.limits().center_of(cells[i]),
                                                  map_.limits().center_of(cells[j]));
      if (std::all_of(line.begin() + 1, line.end(),
                      [&](const CellIndex& c) { return cell_cost(c) <= 1.0; })) {
        break;
      }
    }
    waypoints.push_back(map_.limits().center_of(cells[j]));
    i = j;
  }
  return waypoints;
}

bool RobotExplorer::path_blocked(const std::vector<Vec2>& waypoints, std::size_t from) const {
  for (std::size_t i = from; i + 1 < waypoints.size(); ++i) {
    const auto line = mapping::cells_on_segment(map_.limits(), waypoints[i], waypoints[i + 1]);
    for (std::size_t k = (i == from ? 1 : 0); k < line.size(); ++k) {
      if (!passable(line[k])) return true;  // no search runs: the cost grid
    }
  }
  return false;
}

bool RobotExplorer::is_open(const Vec2& p) const {
  const double half = 0.5 * config_.memory.resolution_m;
  const CellIndex lo = map_.limits().cell_of(p - Vec2(half, half));
  const CellIndex hi = map_.limits().cell_of(p + Vec2(half, half));
  for (int y = lo.y; y <= hi.y; ++y) {
    for (int x = lo.x; x <= hi.x; ++x) {
      if (map_.limits().contains({x, y}) && map_.state({x, y}) == CellState::kUnknown) return true;
    }
  }
  return false;
}

bool RobotExplorer::coarse_explored(const CellIndex& lattice_cell) const {
  const MapLimits& lattice = memory_.coarse_limits();
  const MapLimits& limits = map_.limits();
  if (!lattice.contains(lattice_cell)) return false;
  // The map cells whose centres lie in the lattice cell: x + 0.5 >= (lo - origin) / res.
  const Vec2 lo = lattice.corner_of(lattice_cell);
  const Vec2 hi = lo + Vec2::Constant(lattice.resolution_m());
  auto first = [&](double v, double origin) {
    return static_cast<int>(std::ceil((v - origin) / limits.resolution_m() - 0.5));
  };
  const int x0 = std::max(first(lo.x(), limits.origin_m().x()), 0);
  const int x1 = std::min(first(hi.x(), limits.origin_m().x()), limits.width());
  const int y0 = std::max(first(lo.y(), limits.origin_m().y()), 0);
  const int y1 = std::min(first(hi.y(), limits.origin_m().y()), limits.height());
  std::size_t free = 0;
  std::size_t unknown = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const CellState state = map_.state({x, y});
      if (state == CellState::kUnknown) {
        ++unknown;
      } else if (state == CellState::kFree) {
        if (frontiers_.contains({x, y})) return false;
        ++free;
      }
    }
  }
  const auto cells = static_cast<double>(std::max(0, x1 - x0) * std::max(0, y1 - y0));
  return free > 0 && static_cast<double>(unknown) <= config_.memory.coarse_max_unknown * cells;
}

std::vector<Vec2> RobotExplorer::frontiers_within(const Vec2& p, double radius) const {
  std::vector<Vec2> out;
  for (const CellIndex& f : frontiers_.cells()) {
    const Vec2 c = map_.limits().center_of(f);
    if ((c - p).norm() < radius) out.push_back(c);
  }
  return out;
}

double RobotExplorer::free_distance(const Vec2& p, double angle_rad, double max_m) const {
  const Vec2 end = p + max_m * Vec2(std::cos(angle_rad), std::sin(angle_rad));
  for (const CellIndex& c : mapping::cells_on_segment(map_.limits(), p, end)) {
    if (map_.state(c) == CellState::kOccupied) {
      return (map_.limits().center_of(c) - p).norm();
    }
  }
  return max_m;
}

}  // namespace rfidslam::explore
