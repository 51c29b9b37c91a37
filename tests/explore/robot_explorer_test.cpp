// RobotExplorer: target costs against a full Dijkstra of the world planner, the early-stopped
// selection against Eq. 6 over every frontier, extracted paths free and no longer than their
// cost, bumps and merges.
#include "rfidslam/explore/robot_explorer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <limits>
#include <set>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/explore/utility.hpp"
#include "rfidslam/world/grid_planner.hpp"

namespace rfidslam::explore {
namespace {

/// A 12 m x 8 m room with an inner wall at x = 6 (a door at y in [3, 4]), scanned from a few
/// poses with 360 beams so the map has free space, walls and frontiers.
RobotExplorer mapped_room(const ExploreConfig& config) {
  RobotExplorer ex(RobotId{0}, MapLimits(0.2, Vec2(-1.0, -1.0), 70, 50), config);
  auto range = [](const Vec2& o, double a) {
    const Vec2 d(std::cos(a), std::sin(a));
    double t = 1e9;
    auto hit = [&](double tt) { if (tt > 1e-9) t = std::min(t, tt); };
    if (d.x() > 0) hit((12.0 - o.x()) / d.x());
    if (d.x() < 0) hit((0.0 - o.x()) / d.x());
    if (d.y() > 0) hit((8.0 - o.y()) / d.y());
    if (d.y() < 0) hit((0.0 - o.y()) / d.y());
    if (std::abs(d.x()) > 1e-12) {  // inner wall x = 6 except the door
      const double tw = (6.0 - o.x()) / d.x();
      const double y = o.y() + tw * d.y();
      if (tw > 1e-9 && !(y > 3.0 && y < 4.0)) hit(tw);
    }
    return t;
  };
  for (const Vec2& o : {Vec2(2.0, 2.0), Vec2(4.0, 6.0), Vec2(3.0, 3.5)}) {
    LaserScan scan;
    scan.angle_min_rad = -kPi;
    scan.angle_increment_rad = 2.0 * kPi / 360;
    scan.range_max_m = 4.0;
    for (int i = 0; i < 360; ++i) {
      scan.ranges_m.push_back(static_cast<float>(std::min(range(o, -kPi + i * scan.angle_increment_rad), 4.0)));
    }
    ex.insert_scan(Pose2(o, 0.0), scan);
  }
  return ex;
}

/// Brute force travel costs from p: the world planner's Dijkstra with the start's
/// surroundings opened as the explorer does (free, not bumped cells within the robot radius).
GridMap<float> brute_force_travel(const RobotExplorer& ex, const Vec2& p,
                                  const ExploreConfig& config) {
  GridMap<float> cost = ex.cost_grid();
  const CellIndex start = ex.map().limits().cell_of(p);
  cost.at(start) = 1.0f;
  const int r = static_cast<int>(std::ceil(config.robot_radius_m / 0.2));
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      const CellIndex c{start.x + dx, start.y + dy};
      if (std::hypot(dx, dy) * 0.2 <= config.robot_radius_m &&
          ex.map().state(c) == mapping::CellState::kFree) {
        cost.at(c) = 1.0f;
      }
    }
  }
  return world::travel_cost_from(cost, start);
}

/// mapped_room with 6 F_o cells and 40 visits of robot 1 at random places, so that utilities
/// differ and the search has to go far.
RobotExplorer room_with_others(const ExploreConfig& config, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> y(1.0, 7.0), any_x(0.0, 12.0);
  RobotExplorer ex = mapped_room(config);
  for (int k = 0; k < 6; ++k) ex.memory().add_other_frontier(Vec2(any_x(rng), y(rng)));
  for (int k = 0; k < 40; ++k) ex.memory().add_visited(Vec2(any_x(rng), y(rng)), 5.0 * k, RobotId{1});
  return ex;
}

TEST(RobotExplorer, TargetCostEqualsWorldDijkstraAndPathIsFree) {
  ExploreConfig config;
  const RobotExplorer ex = mapped_room(config);
  ASSERT_GT(ex.frontiers().size(), 10u);
  const Vec2 start(2.0, 2.0);
  const std::optional<Plan> plan = ex.select_target(start, 0.0);
  ASSERT_TRUE(plan.has_value());
  const GridMap<float> travel = world::travel_cost_from(ex.cost_grid(), ex.map().limits().cell_of(start));
  EXPECT_NEAR(plan->cost_m, travel.at(plan->target), 1e-4);
  // Eq. 6 with no information from others: the cheapest reachable frontier where the footprint
  // is clear wins.
  EXPECT_EQ(ex.cost_grid().at(plan->target), 1.0f);
  for (const CellIndex& f : ex.frontiers().cells()) {
    if (std::isfinite(travel.at(f)) && ex.cost_grid().at(f) <= 1.0f) {
      EXPECT_GE(travel.at(f), plan->cost_m - 1e-4);
    }
  }
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < plan->waypoints.size(); ++i) {
    length += (plan->waypoints[i + 1] - plan->waypoints[i]).norm();
  }
  EXPECT_LE(length, plan->cost_m + 1e-6) << "shortcuts never make a path longer";
  EXPECT_FALSE(ex.path_blocked(plan->waypoints, 0));
  EXPECT_EQ(ex.map().limits().cell_of(plan->waypoints.back()), plan->target);
}

// The search stops early (once nothing left can beat the best); against Eq. 6 evaluated over
// every frontier with a full Dijkstra of the world planner, with F_o cells and other robots'
// visits in memory so that utilities differ and the search has to go far.
TEST(RobotExplorer, EarlyStoppedSelectionEqualsBruteForceEquation6) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> x(1.0, 5.5), y(1.0, 7.0);
  ExploreConfig config;
  RobotExplorer ex = room_with_others(config, rng);
  int differing_utilities = 0;
  int clear_targets = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Vec2 p(x(rng), y(rng));
    const double t = 10.0 * trial;
    const auto plan = ex.select_target(p, t);
    const GridMap<float> travel = brute_force_travel(ex, p, config);
    // Eq. 6 over the frontier cells where the footprint is clear (cost 1 in the explorer's
    // grid), or over all of them when none of those is reachable.
    double best = -1e300;
    bool any_clear = false;
    std::set<double> utilities;
    for (const bool clear_only : {true, false}) {
      for (const CellIndex& f : ex.frontiers().cells()) {
        if (!std::isfinite(travel.at(f)) || (clear_only && ex.cost_grid().at(f) > 1.0f)) continue;
        const double u = frontier_utility(ex.map().limits().center_of(f), t, ex.memory(), config.utility);
        utilities.insert(u);
        best = std::max(best, u - config.beta * travel.at(f));
        any_clear = any_clear || clear_only;
      }
      if (best > -1e300) break;
    }
    clear_targets += any_clear;
    ASSERT_EQ(plan.has_value(), best > -1e300) << trial;
    if (!plan) continue;
    differing_utilities += utilities.size() > 1;
    EXPECT_NEAR(plan->utility - config.beta * plan->cost_m, best, 1e-4) << trial;
    EXPECT_NEAR(plan->cost_m, travel.at(plan->target), 1e-4) << trial;
    EXPECT_LE(plan->candidates, ex.frontiers().size());
  }
  EXPECT_GT(differing_utilities, 10) << "the case must exercise the utility, not only the cost";
  EXPECT_GT(clear_targets, 10);
}

/// Free space around the origin (one 360-beam scan at max range) with a wall of bumped cells
/// at x = 0.1 m across the map and a gap of `gap` cells at y = 0.
RobotExplorer walled(const ExploreConfig& config, int gap) {
  RobotExplorer ex(RobotId{0}, MapLimits(0.2, Vec2(-5.0, -5.0), 50, 50), config);
  LaserScan scan;
  scan.angle_min_rad = -kPi;
  scan.angle_increment_rad = 2.0 * kPi / 720;
  scan.range_max_m = 4.0;
  scan.ranges_m.assign(720, 4.0f);
  ex.insert_scan(Pose2(Vec2(0.0, 0.0), 0.0), scan);
  for (int k = -25; k < 25; ++k) {
    if (k >= 0 && k < gap) continue;
    EXPECT_TRUE(ex.mark_blocked(Vec2(0.1, 0.2 * k + 0.1)));
  }
  return ex;
}

// Soft inflation (hand-made walls): a cell with a wall on one side within the radius costs
// inflated_cost, a gap of one cell (blocking cells on opposite sides) is blocked, a door of two
// cells is passed at a cost; with inflated_cost = +inf (hard inflation) that door is closed.
TEST(RobotExplorer, SoftInflationPassesATwoCellDoorButNotAOneCellGap) {
  ExploreConfig config;
  const CellIndex left = MapLimits(0.2, Vec2(-5.0, -5.0), 50, 50).cell_of(Vec2(-2.0, 0.1));
  const CellIndex right = MapLimits(0.2, Vec2(-5.0, -5.0), 50, 50).cell_of(Vec2(2.0, 0.1));
  {
    const RobotExplorer ex = walled(config, 2);
    const MapLimits& l = ex.map().limits();
    const CellIndex door = l.cell_of(Vec2(0.1, 0.1));
    EXPECT_FALSE(std::isfinite(ex.cost_grid().at(l.cell_of(Vec2(0.1, -1.0)))));  // the wall
    EXPECT_FLOAT_EQ(ex.cost_grid().at(l.cell_of(Vec2(-0.1, -1.0))), 5.0f);      // beside it
    EXPECT_FLOAT_EQ(ex.cost_grid().at(l.cell_of(Vec2(-0.5, -1.0))), 1.0f);      // clear
    EXPECT_FLOAT_EQ(ex.cost_grid().at(door), 5.0f);
    EXPECT_FLOAT_EQ(ex.cost_grid().at({door.x, door.y + 1}), 5.0f);
    const GridMap<float> travel = world::travel_cost_from(ex.cost_grid(), left);
    ASSERT_TRUE(std::isfinite(travel.at(right)));
    // Straight through the door: 4 m, and the one door cell at cost 5 makes its two steps
    // 0.2 * (1 + 5) / 2 = 0.6 m each instead of 0.2 m: 4.8 m.
    EXPECT_NEAR(travel.at(right), 4.8, 1e-4);
  }
  {
    const RobotExplorer ex = walled(config, 1);
    EXPECT_FALSE(std::isfinite(ex.cost_grid().at(ex.map().limits().cell_of(Vec2(0.1, 0.1)))));
    EXPECT_FALSE(std::isfinite(world::travel_cost_from(ex.cost_grid(), left).at(right)));
  }
  {
    config.inflated_cost = std::numeric_limits<double>::infinity();
    const RobotExplorer ex = walled(config, 2);
    EXPECT_FALSE(std::isfinite(world::travel_cost_from(ex.cost_grid(), left).at(right)));
    EXPECT_TRUE(std::isfinite(world::travel_cost_from(ex.cost_grid(), left).at(
        ex.map().limits().cell_of(Vec2(-2.0, 2.0)))));
  }
}

// A robot that drove through a gap keeps it open: the map may later show the gap narrower than
// the footprint (here: one cell), but the cells its centre passed stay passable at the
// inflated cost, so it can always get back out (the Willow Garage traps, docs). Bumped cells
// stay blocked even when driven.
TEST(RobotExplorer, CellsTheRobotDroveThroughAreNeverBlocked) {
  ExploreConfig config;
  RobotExplorer ex = walled(config, 1);
  const MapLimits& l = ex.map().limits();
  const CellIndex left = l.cell_of(Vec2(-2.0, 0.1));
  const CellIndex right = l.cell_of(Vec2(2.0, 0.1));
  ASSERT_FALSE(std::isfinite(world::travel_cost_from(ex.cost_grid(), left).at(right)));
  // Drive at a slant through the gap cell (0.1, 0.1): the corner cells of each diagonal step
  // that are not occupied are marked too, so the 8-connected planner can follow.
  ex.mark_driven(Vec2(-1.0, -0.4), Vec2(1.0, 0.6));
  EXPECT_FLOAT_EQ(ex.cost_grid().at(l.cell_of(Vec2(0.1, 0.1))), 5.0f);
  const GridMap<float> travel = world::travel_cost_from(ex.cost_grid(), left);
  EXPECT_TRUE(std::isfinite(travel.at(right)));
  // Away from the driven cells the wall still blocks.
  EXPECT_FALSE(std::isfinite(ex.cost_grid().at(l.cell_of(Vec2(0.1, -2.1)))));
  // A cell the robot bumped into is not opened by driving next to or through it.
  ex.mark_driven(Vec2(0.1, -2.9), Vec2(0.1, -2.5));
  EXPECT_FALSE(std::isfinite(ex.cost_grid().at(l.cell_of(Vec2(0.1, -2.7)))));
}

// The plan log's report (select_target with a TargetReport) chooses what the early-stopped
// search chooses; its chosen terms are U(f)'s, and its runner-up is Eq. 6's best over the
// frontier cells of the same kind outside the chosen cell's cluster, by brute force (a full
// Dijkstra of the world planner, clusters by a flood fill of the frontier set).
TEST(RobotExplorer, TargetReportIsTheChoiceAndTheBestOnAnotherFrontier) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> x(1.0, 5.5), y(1.0, 7.0);
  ExploreConfig config;
  RobotExplorer ex = room_with_others(config, rng);
  const MapLimits& l = ex.map().limits();
  int runner_ups = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const Vec2 p(x(rng), y(rng));
    const double t = 10.0 * trial;
    const std::optional<Plan> plan = ex.select_target(p, t);
    TargetReport report;
    const std::optional<Plan> logged = ex.select_target(p, t, report);
    ASSERT_EQ(plan.has_value(), logged.has_value());
    ASSERT_EQ(plan.has_value(), report.chosen.has_value());
    if (!plan) continue;
    EXPECT_EQ(logged->target, plan->target);
    EXPECT_EQ(logged->cost_m, plan->cost_m);
    EXPECT_EQ(logged->waypoints, plan->waypoints);
    EXPECT_EQ(logged->candidates, plan->candidates);
    const ScoredFrontier& chosen = *report.chosen;
    EXPECT_EQ(chosen.cell, plan->target);
    const UtilityTerms terms = frontier_utility_terms(chosen.position_m, t, ex.memory(),
                                                      config.utility, &ex.map());
    EXPECT_EQ(chosen.k, terms.k);
    EXPECT_EQ(chosen.penalty, terms.penalty);
    EXPECT_EQ(chosen.k - chosen.penalty, plan->utility);
    EXPECT_DOUBLE_EQ(chosen.score, plan->utility - config.beta * plan->cost_m);
    const GridMap<float> travel = brute_force_travel(ex, p, config);
    std::set<std::pair<int, int>> cluster{{plan->target.x, plan->target.y}};
    for (bool grew = true; grew;) {
      grew = false;
      for (const CellIndex& f : ex.frontiers().cells()) {
        if (cluster.contains({f.x, f.y})) continue;
        for (int dy = -1; dy <= 1 && !cluster.contains({f.x, f.y}); ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if (cluster.contains({f.x + dx, f.y + dy})) {
              cluster.insert({f.x, f.y});
              grew = true;
              break;
            }
          }
        }
      }
    }
    EXPECT_EQ(report.cluster_cells, cluster.size());
    std::size_t reachable = 0;
    double best = -std::numeric_limits<double>::infinity();
    for (const CellIndex& f : ex.frontiers().cells()) {
      if (!std::isfinite(travel.at(f))) continue;
      ++reachable;
      const bool inflated = ex.cost_grid().at(f) > 1.0f;
      if (inflated != chosen.inflated || cluster.contains({f.x, f.y})) continue;
      best = std::max(best, frontier_utility(l.center_of(f), t, ex.memory(), config.utility) -
                                config.beta * travel.at(f));
    }
    EXPECT_EQ(report.reachable, reachable) << trial;
    ASSERT_EQ(report.runner_up.has_value(), std::isfinite(best)) << trial;
    if (!report.runner_up) continue;
    ++runner_ups;
    EXPECT_NEAR(report.runner_up->score, best, 1e-4) << trial;
    EXPECT_LE(report.runner_up->score, chosen.score);
    EXPECT_FALSE(cluster.contains({report.runner_up->cell.x, report.runner_up->cell.y}));
  }
  EXPECT_GT(runner_ups, 6);
}

// The utility variants of the sweep (kleiner-fig3c-utility): one visit of another robot 3 m
// from f weighs 1 - 3/5 at eps = 5 m, nothing with a visit radius of 2.5 m, and 1 - exp(-P)
// when saturated; the robot's own visits never count.
TEST(Utility, VisitRadiusAndSaturationChangeOnlyThePenalty) {
  TagMemoryConfig mc;
  RobotMemory memory(RobotId{0}, MapLimits(0.5, Vec2(0.0, 0.0), 40, 40), mc);
  const Vec2 f(5.25, 5.25);  // a bucket centre: visits are kept at bucket centres
  memory.add_visited(f + Vec2(3.0, 0.0), 10.0, RobotId{1});
  memory.add_visited(f + Vec2(0.0, 1.0), 10.0, RobotId{0});
  UtilityConfig u;
  u.k_radius_m = 0.0;
  EXPECT_NEAR(frontier_utility(f, 10.0, memory, u), -0.4, 1e-9);
  u.visit_radius_m = 2.5;
  EXPECT_NEAR(frontier_utility(f, 10.0, memory, u), 0.0, 1e-9);
  u.visit_radius_m = 0.0;
  u.variant = UtilityVariant::kSaturate;
  u.gamma = 3.0;
  EXPECT_NEAR(frontier_utility(f, 10.0, memory, u), -3.0 * (1.0 - std::exp(-0.4)), 1e-9);
  u.visit_radius_m = -1.0;
  EXPECT_THROW(u.validate(), ConfigError);
}

// The two rejected variants of session 6 (docs/exploration.md): with line_of_sight a visit
// behind a wall of the robot's map does not count; with unseen_only a visit counts only while
// its map cell is unknown to the robot; without the robot's map both count every visit.
TEST(Utility, LineOfSightAndUnseenOnlyAskTheRobotsMap) {
  RobotMemory memory(RobotId{0}, MapLimits(0.5, Vec2(0.0, 0.0), 20, 20), TagMemoryConfig{});
  mapping::OccupancyGrid map(MapLimits(0.2, Vec2(0.0, 0.0), 50, 50), {});
  const Vec2 f(5.25, 5.25);
  const Vec2 visit = f + Vec2(3.0, 0.0);
  memory.add_visited(visit, 10.0, RobotId{1});
  UtilityConfig u;
  u.k_radius_m = 0.0;
  u.variant = UtilityVariant::kLineOfSight;
  EXPECT_NEAR(frontier_utility(f, 10.0, memory, u, &map), -0.4, 1e-9);  // nothing in between
  for (int y = 0; y < 50; ++y) map.set_log_odds({32, y}, 3.0f);           // a wall at x = 6.5 m
  ASSERT_EQ(map.state({32, 26}), mapping::CellState::kOccupied);
  EXPECT_NEAR(frontier_utility(f, 10.0, memory, u, &map), 0.0, 1e-9);
  EXPECT_NEAR(frontier_utility(f, 10.0, memory, u), -0.4, 1e-9);  // no map: every visit
  u.variant = UtilityVariant::kUnseenOnly;
  EXPECT_NEAR(frontier_utility(f, 10.0, memory, u, &map), -0.4, 1e-9);  // unknown to robot 0
  map.set_log_odds(map.limits().cell_of(visit), -3.0f);
  EXPECT_NEAR(frontier_utility(f, 10.0, memory, u, &map), 0.0, 1e-9);
}

// Session 7's variants (docs/exploration.md): with count_place_once a bucket that two other
// robots visited counts once; with skip_own_places others' visits where this robot has been
// itself do not count (its planned, not yet driven places do).
TEST(Utility, CountPlaceOnceAndSkipOwnPlacesChangeOnlyThePenalty) {
  RobotMemory memory(RobotId{0}, MapLimits(0.5, Vec2(0.0, 0.0), 40, 40), TagMemoryConfig{});
  const Vec2 f(5.25, 5.25);
  const Vec2 corridor = f + Vec2(3.0, 0.0);  // weight 1 - 3/5 per visit
  const Vec2 room = f + Vec2(0.0, 2.0);      // weight 1 - 2/5
  memory.add_visited(corridor, 10.0, RobotId{1});
  memory.add_visited(corridor, 10.0, RobotId{2});
  memory.add_visited(room, 10.0, RobotId{1});
  UtilityConfig u;
  u.k_radius_m = 0.0;
  EXPECT_NEAR(frontier_utility(f, 10.0, memory, u), -(0.4 + 0.4 + 0.6), 1e-9);
  u.variant = UtilityVariant::kCountPlaceOnce;
  EXPECT_NEAR(frontier_utility(f, 10.0, memory, u), -(0.4 + 0.6), 1e-9);
  u.variant = UtilityVariant::kSkipOwnPlaces;
  EXPECT_NEAR(frontier_utility(f, 10.0, memory, u), -(0.4 + 0.4 + 0.6), 1e-9);
  memory.add_visited(corridor, 5.0, RobotId{0});  // robot 0 drove the corridor too
  memory.add_visited(room, 50.0, RobotId{0});     // and plans to get into the room
  EXPECT_NEAR(frontier_utility(f, 10.0, memory, u), -0.6, 1e-9);
  EXPECT_TRUE(memory.self_visited(corridor, 10.0));
  EXPECT_FALSE(memory.self_visited(room, 10.0));
  EXPECT_TRUE(memory.self_visited(room, 50.0));
}

// Session 5's variant: near a frontier cell that another robot reported open (k(f) = 1), only
// others' planned visits count; where k(f) = 0 every visit does. Every variant has a name.
TEST(Utility, OpenIgnoresPastCountsOnlyPlannedVisitsNearReportedFrontiers) {
  RobotMemory memory(RobotId{0}, MapLimits(0.5, Vec2(0.0, 0.0), 40, 40), TagMemoryConfig{});
  const Vec2 f(5.25, 5.25);
  memory.add_visited(f + Vec2(3.0, 0.0), 10.0, RobotId{1});  // past at t = 10: weight 0.4
  memory.add_visited(f + Vec2(0.0, 2.0), 50.0, RobotId{1});  // planned: weight 0.6
  memory.add_other_frontier(f + Vec2(0.0, 0.5));
  UtilityConfig u;
  u.variant = UtilityVariant::kOpenIgnoresPast;
  EXPECT_NEAR(frontier_utility(f, 10.0, memory, u), 1.0 - 0.6, 1e-9);
  u.variant = UtilityVariant::kDefault;
  EXPECT_NEAR(frontier_utility(f, 10.0, memory, u), 1.0 - 1.0, 1e-9);
  u.k_radius_m = 0.0;  // k(f) = 0: every visit counts
  u.variant = UtilityVariant::kOpenIgnoresPast;
  EXPECT_NEAR(frontier_utility(f, 10.0, memory, u), -1.0, 1e-9);
  for (const UtilityVariant v :
       {UtilityVariant::kDefault, UtilityVariant::kSaturate, UtilityVariant::kOpenIgnoresPast,
        UtilityVariant::kUnseenOnly, UtilityVariant::kLineOfSight, UtilityVariant::kCountPlaceOnce,
        UtilityVariant::kSkipOwnPlaces}) {
    EXPECT_EQ(parse_utility_variant(to_string(v)), v);
  }
  EXPECT_THROW(parse_utility_variant("los"), ConfigError);
}

// The coarse map's own cells (tag layout version 2): a lattice cell is explored when the map
// cells whose centres lie in it hold known free space, no frontier cell and at most a quarter
// unknown; against a count over every map cell.
TEST(RobotExplorer, CoarseExploredEqualsACountOverTheMapCells) {
  ExploreConfig config;
  config.memory.coarse_cells = 16;
  config.memory.coarse_cell_m = 1.0;
  const RobotExplorer ex = mapped_room(config);
  const MapLimits& lattice = ex.memory().coarse_limits();
  const MapLimits& limits = ex.map().limits();
  int explored = 0;
  int not_explored = 0;
  for (int y = 0; y < lattice.height(); ++y) {
    for (int x = 0; x < lattice.width(); ++x) {
      const Vec2 lo = lattice.center_of({x, y}) - Vec2(0.5, 0.5);
      std::size_t free = 0, unknown = 0, cells = 0;
      bool frontier = false;
      for (std::size_t i = 0; i < limits.cell_count(); ++i) {
        const CellIndex c = limits.unlinear(i);
        const Vec2 p = limits.center_of(c);
        if (p.x() < lo.x() || p.y() < lo.y() || p.x() >= lo.x() + 1.0 || p.y() >= lo.y() + 1.0) continue;
        ++cells;
        const mapping::CellState state = ex.map().state(c);
        unknown += state == mapping::CellState::kUnknown ? 1 : 0;
        free += state == mapping::CellState::kFree ? 1 : 0;
        frontier = frontier || ex.frontiers().contains(c);
      }
      const bool expected = free > 0 && !frontier && unknown * 4 <= cells;
      EXPECT_EQ(ex.coarse_explored({x, y}), expected) << x << " " << y;
      (expected ? explored : not_explored) += 1;
    }
  }
  EXPECT_GT(explored, 10) << "the scanned west room";
  EXPECT_GT(not_explored, 10) << "the east room, the door, the margins";
  EXPECT_TRUE(ex.coarse_explored(lattice.cell_of(Vec2(2.5, 2.5))));
  EXPECT_FALSE(ex.coarse_explored(lattice.cell_of(Vec2(9.5, 4.5))));
  EXPECT_FALSE(ex.coarse_explored({-1, 0}));
}

// With coarse cells read as explored around a frontier cell, U(f) loses explored_penalty; and the
// selection then goes elsewhere when the penalty outweighs the extra travel.
TEST(Utility, ExploredPenaltyWhereOthersReportedTheAreaExplored) {
  ExploreConfig config;
  config.memory.coarse_cells = 16;
  config.memory.coarse_cell_m = 1.0;
  config.utility.explored_penalty = 1.0;
  RobotExplorer ex = mapped_room(config);
  const Vec2 start(2.0, 2.0);
  const std::optional<Plan> before = ex.select_target(start, 0.0);
  ASSERT_TRUE(before.has_value());
  // Another robot reports the 3 x 3 lattice cells around the chosen target explored.
  const CellIndex t = ex.memory().coarse_limits().cell_of(before->target_m);
  TagContent tag;
  tag.coarse = CoarseWindow{1.0, 3, Vec2(-1.5, -1.5), std::vector<std::uint8_t>(9, 1)};
  sync_coarse(ex.memory(), tag, ex.memory().coarse_limits().center_of(t),
              [](const CellIndex&) { return false; });
  EXPECT_EQ(ex.memory().explored_count(), 9u);
  const UtilityTerms terms =
      frontier_utility_terms(before->target_m, 0.0, ex.memory(), config.utility, &ex.map());
  EXPECT_DOUBLE_EQ(terms.penalty, 1.0);
  const std::optional<Plan> after = ex.select_target(start, 0.0);
  ASSERT_TRUE(after.has_value());
  EXPECT_FALSE(ex.memory().explored_around(after->target_m, 0.2));
  EXPECT_NE(after->target, before->target);
  config.utility.explored_penalty = -1.0;
  EXPECT_THROW(config.utility.validate(), ConfigError);
}

TEST(RobotExplorer, BumpedCellsAreNeverPlannedThroughAndBlacklistHidesTargets) {
  ExploreConfig config;
  RobotExplorer ex = mapped_room(config);
  const Vec2 start(2.0, 2.0);
  const auto first = ex.select_target(start, 0.0);
  ASSERT_TRUE(first);
  ex.blacklist(first->target_m);
  EXPECT_TRUE(ex.is_blacklisted(first->target));
  const auto second = ex.select_target(start, 0.0);
  ASSERT_TRUE(second);
  EXPECT_GT((second->target_m - first->target_m).norm(), config.blacklist_radius_m - 0.2);
  ex.mark_blocked(Vec2(3.0, 3.0));
  EXPECT_FALSE(std::isfinite(ex.cost_grid().at(ex.map().limits().cell_of(Vec2(3.0, 3.0)))));
}

TEST(RobotExplorer, MergeCopiesOnlyCellsUnknownHere) {
  ExploreConfig config;
  const RobotExplorer full = mapped_room(config);
  RobotExplorer empty(RobotId{1}, full.map().limits(), config);
  const std::size_t copied = empty.merge_map(full.map());
  EXPECT_EQ(copied, full.map().count(mapping::CellState::kFree) +
                        full.map().count(mapping::CellState::kOccupied));
  EXPECT_EQ(empty.frontiers().size(), full.frontiers().size());
  EXPECT_EQ(empty.merge_map(full.map()), 0u);
}

}  // namespace
}  // namespace rfidslam::explore
