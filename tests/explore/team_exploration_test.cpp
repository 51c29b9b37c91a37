// Team exploration scenarios on small generated floor plans with fixed seeds.
#include "rfidslam/explore/team_exploration.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <string>

#include "rfidslam/explore/fig3c.hpp"

#include "rfidslam/world/generator.hpp"

namespace rfidslam::explore {
namespace {

world::World small_world(std::uint64_t seed) {
  world::FloorPlanConfig plan{.free_area_m2 = 120.0, .seed = seed};
  return world::generate_floor_plan(plan);
}

ExploreConfig team_config(int robots, Coordination mode) {
  ExploreConfig c;
  c.robots = robots;
  c.coordination = mode;
  c.time_limit_s = 900.0;
  c.start_interval_s = 30.0;
  return c;
}

TEST(TeamExploration, SingleRobotExploresMostOfASmallBuilding) {
  const world::World w = small_world(3);
  const ExplorationResult r = run_team_exploration(w, team_config(1, Coordination::kNone), 1);
  EXPECT_GT(r.coverage, 0.9);
  EXPECT_GT(r.distance_m, 10.0);
  EXPECT_NEAR(r.score, r.explored_m2 / r.distance_m, 1e-9);
  EXPECT_EQ(r.robots.size(), 1u);
  EXPECT_DOUBLE_EQ(r.overlap, 0.0);
  EXPECT_TRUE(r.tags.empty()) << "no tags without rfid coordination";
}

// Coarse maps on the tags (layout version 2): the second robot reads the first one's explored
// cells; the run is reproducible; without them the field stays NaN.
TEST(TeamExploration, CoarseMapsOnTagsAreReadAndTheRunIsReproducible) {
  const world::World w = world::generate_floor_plan({.free_area_m2 = 150.0, .seed = 2});
  ExploreConfig c = team_config(2, Coordination::kRfid);
  c.memory.coarse_cells = 0;
  const ExplorationResult plain = run_team_exploration(w, c, 25);
  EXPECT_TRUE(std::isnan(plain.robots[1].coarse_read_m2));
  c.memory.coarse_cells = 16;
  c.memory.coarse_cell_m = 1.5;
  const ExplorationResult a = run_team_exploration(w, c, 25);
  const ExplorationResult b = run_team_exploration(w, c, 25);
  EXPECT_EQ(a.distance_m, b.distance_m);
  EXPECT_EQ(a.explored_m2, b.explored_m2);
  EXPECT_EQ(a.robots[1].coarse_read_m2, b.robots[1].coarse_read_m2);
  EXPECT_GT(a.robots[1].coarse_read_m2, 10.0) << "robot 1 read robot 0's explored cells";
  EXPECT_EQ(a.tag_traffic.decoded.rejected(), a.tag_traffic.decoded[DecodeStatus::kBadCrc])
      << "only cut-short writes are rejected";
  EXPECT_GT(a.tag_traffic.decoded[DecodeStatus::kOk], 10u);
}

// ExploreConfig::coarse_oracle (a diagnostic bound, session 11): the second robot gets the first
// one's explored cells without reading them on tags, so it knows of more area; without coarse
// maps, or without tags, there is nothing to share and the run is the same.
TEST(TeamExploration, CoarseOracleSharesExploredCellsOnlyWhereThereAreCoarseMaps) {
  const world::World w = world::generate_floor_plan({.free_area_m2 = 150.0, .seed = 2});
  ExploreConfig c = team_config(2, Coordination::kRfid);
  const ExplorationResult tags = run_team_exploration(w, c, 25);
  c.coarse_oracle = true;
  const ExplorationResult oracle = run_team_exploration(w, c, 25);
  const ExplorationResult again = run_team_exploration(w, c, 25);
  EXPECT_EQ(oracle.distance_m, again.distance_m);
  EXPECT_EQ(oracle.robots[1].coarse_read_m2, again.robots[1].coarse_read_m2);
  EXPECT_GT(oracle.robots[1].coarse_read_m2, tags.robots[1].coarse_read_m2 + 10.0);
  EXPECT_NE(oracle.distance_m, tags.distance_m);
  for (const Coordination mode : {Coordination::kRfid, Coordination::kNone}) {
    ExploreConfig off = team_config(2, mode);
    off.memory.coarse_cells = mode == Coordination::kRfid ? 0 : off.memory.coarse_cells;
    const ExplorationResult plain = run_team_exploration(w, off, 25);
    off.coarse_oracle = true;
    const ExplorationResult with = run_team_exploration(w, off, 25);
    EXPECT_EQ(plain.distance_m, with.distance_m) << to_string(mode);
    EXPECT_EQ(plain.explored_m2, with.explored_m2) << to_string(mode);
  }
}

TEST(TeamExploration, SameSeedSameResult) {
  const world::World w = small_world(4);
  const ExplorationResult a = run_team_exploration(w, team_config(2, Coordination::kRfid), 7);
  const ExplorationResult b = run_team_exploration(w, team_config(2, Coordination::kRfid), 7);
  EXPECT_EQ(a.distance_m, b.distance_m);
  EXPECT_EQ(a.explored_m2, b.explored_m2);
  EXPECT_EQ(a.tags.size(), b.tags.size());
}

}  // namespace
}  // namespace rfidslam::explore

namespace rfidslam::explore {
namespace {

TEST(TeamExploration, TwoRobotsWithTagsBeatTwoRobotsAlone) {
  // Fixed seeds chosen once (a scan of start seeds 1-30, docs/exploration.md: one case, not the
  // average); the difference must come from the tags: the second robot read them and
  // overlapped less.
  const world::World w = world::generate_floor_plan({.free_area_m2 = 150.0, .seed = 2});
  ExploreConfig c = team_config(2, Coordination::kNone);
  const ExplorationResult alone = run_team_exploration(w, c, 25);
  c.coordination = Coordination::kRfid;
  const ExplorationResult tags = run_team_exploration(w, c, 25);
  EXPECT_GT(tags.score, 1.2 * alone.score);
  EXPECT_LT(tags.overlap, alone.overlap);
  EXPECT_GT(tags.tag_traffic.transactions, tags.tags.size()) << "tags were read, not only dropped";
  EXPECT_GT(tags.robots[1].tag_reads, 0);
  EXPECT_GE(tags.coverage, c.coverage_target - 1e-9);
  EXPECT_GE(alone.coverage, c.coverage_target - 1e-9);
}

}  // namespace
}  // namespace rfidslam::explore

namespace rfidslam::explore {
namespace {

// With one robot there is nobody to coordinate with: its own tags (read back, its own visited
// cells and frontiers on them) and the stops to drop them must not change what it does.
TEST(TeamExploration, OneRobotBehavesAlikeInEveryMode) {
  const world::World w = fig3c_world(263.0);
  const ExplorationResult none = run_team_exploration(w, team_config(1, Coordination::kNone), 5);
  for (const Coordination mode : {Coordination::kRfid, Coordination::kFull, Coordination::kRadio}) {
    SCOPED_TRACE(std::string(to_string(mode)));
    const ExplorationResult r = run_team_exploration(w, team_config(1, mode), 5);
    EXPECT_EQ(r.score, none.score);
    EXPECT_EQ(r.distance_m, none.distance_m);
    EXPECT_EQ(r.explored_m2, none.explored_m2);
    EXPECT_EQ(r.plans, none.plans);
    EXPECT_EQ(r.robots[0].bumps, none.robots[0].bumps);
    EXPECT_EQ(r.victims_found.size(), none.victims_found.size());
    // The same poses in the same order; rfid only stands still while it drops a tag.
    std::vector<Vec2> a, b;
    for (const StampedPose& p : none.robots[0].path) a.push_back(p.pose.translation());
    for (const StampedPose& p : r.robots[0].path) {
      if (b.empty() || b.back() != p.pose.translation()) b.push_back(p.pose.translation());
    }
    a.erase(std::unique(a.begin(), a.end()), a.end());
    EXPECT_EQ(a, b);
    if (mode == Coordination::kRfid) {
      EXPECT_GT(r.tags.size(), 3u);
      EXPECT_GT(r.tag_traffic.transactions, r.tags.size()) << "it read its own tags again";
      EXPECT_GT(r.end_s, none.end_s) << "the drops took time";
    } else {
      EXPECT_EQ(r.end_s, none.end_s);
    }
  }
}

// A magazine too small for the building: rationed (magazine_reserve 0.5), the second half of the
// tags goes down ever sparser (tag k at least reserve / tags_left times the spacing from every
// earlier one) and later; with a fixed spacing the magazine is empty early.
TEST(TeamExploration, ARationedMagazineLastsLongerWithSparserTags) {
  const world::World w = fig3c_world(263.0);
  ExploreConfig c = team_config(1, Coordination::kRfid);
  c.tags_per_robot = 20;
  c.magazine_reserve = 0.5;
  EXPECT_EQ(c.drop_spacing_factor(20), 1.0);
  EXPECT_EQ(c.drop_spacing_factor(10), 1.0);
  EXPECT_DOUBLE_EQ(c.drop_spacing_factor(5), 2.0);
  EXPECT_DOUBLE_EQ(c.drop_spacing_factor(1), 10.0);
  const ExplorationResult rationed = run_team_exploration(w, c, 5);
  c.magazine_reserve = 0.0;
  EXPECT_EQ(c.drop_spacing_factor(1), 1.0);
  const ExplorationResult fixed = run_team_exploration(w, c, 5);
  ASSERT_EQ(fixed.tags.size(), 20u) << "the fixed spacing empties the magazine";
  ASSERT_GT(rationed.tags.size(), 12u);
  // One robot drives the same way in both (OneRobotBehavesAlikeInEveryMode): the first half of
  // the magazine lies at the same places.
  for (std::size_t k = 0; k < 10; ++k) EXPECT_EQ(rationed.tags[k].position, fixed.tags[k].position);
  for (std::size_t k = 10; k < rationed.tags.size(); ++k) {
    double nearest = 1e9;
    for (std::size_t i = 0; i < k; ++i) {
      nearest = std::min(nearest, (rationed.tags[k].position - rationed.tags[i].position).norm());
    }
    EXPECT_GE(nearest, 10.0 / static_cast<double>(20 - k) - 1e-9) << "tag " << k;
  }
  EXPECT_GT(rationed.tags.back().t_s, fixed.tags.back().t_s + 30.0) << "the last tag went down later";
}

// The plan log records every target selection of the run without changing the run, repeats
// with the seed, and its CSV has the documented columns with a value in every field of a row
// that has a target.
TEST(TeamExploration, PlanLogRecordsEveryPlanAndLeavesTheRunUnchanged) {
  const world::World w = small_world(4);
  const ExploreConfig c = team_config(3, Coordination::kRfid);
  const ExplorationResult plain = run_team_exploration(w, c, 7);
  std::vector<PlanRecord> log;
  const ExplorationResult logged = run_team_exploration(w, c, 7, &log);
  EXPECT_EQ(logged.distance_m, plain.distance_m);
  EXPECT_EQ(logged.explored_m2, plain.explored_m2);
  EXPECT_EQ(logged.end_s, plain.end_s);
  EXPECT_EQ(logged.tags.size(), plain.tags.size());
  ASSERT_EQ(log.size(), plain.plans);
  std::vector<PlanRecord> again;
  run_team_exploration(w, c, 7, &again);
  const std::string csv = plan_log_csv(log);
  EXPECT_EQ(plan_log_csv(again), csv);

  std::vector<int> plans_per_robot(3, 0);
  bool penalised = false;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const PlanRecord& r = log[i];
    if (i > 0) {
      EXPECT_GE(r.t_s, log[i - 1].t_s);
    }
    if (plans_per_robot[r.robot.value]++ == 0) {
      EXPECT_EQ(r.reason, PlanReason::kNoPlan);
    }
    if (!r.report.chosen) continue;
    EXPECT_NEAR(r.report.chosen->score,
                r.report.chosen->k - r.report.chosen->penalty - c.beta * r.report.chosen->cost_m,
                1e-12);
    if (r.report.runner_up) {
      EXPECT_LE(r.report.runner_up->score, r.report.chosen->score);
    }
    penalised = penalised || r.report.chosen->penalty > 0.0;
  }
  EXPECT_TRUE(penalised) << "the robots learnt others' visits from the tags";
  for (int robot = 0; robot < 3; ++robot) {
    EXPECT_EQ(plans_per_robot[robot], logged.robots[robot].plans);
  }

  std::istringstream lines(csv);
  std::string header;
  std::getline(lines, header);
  EXPECT_EQ(header,
            "t_s,robot,x_m,y_m,reason,reachable,target_x_m,target_y_m,inflated,k,penalty,"
            "utility,cost_m,score,cluster_cells,runner_x_m,runner_y_m,runner_k,runner_penalty,"
            "runner_utility,runner_cost_m,runner_score");
  std::size_t rows = 0;
  for (std::string line; std::getline(lines, line); ++rows) {
    std::vector<std::string> fields;
    std::stringstream cells(line);
    for (std::string f; std::getline(cells, f, ',');) fields.push_back(f);
    if (line.back() == ',') fields.emplace_back();
    ASSERT_EQ(fields.size(), plan_log_columns().size()) << line;
    const std::size_t filled = log[rows].report.runner_up ? fields.size() : 15;
    if (!log[rows].report.chosen) continue;
    for (std::size_t k = 0; k < filled; ++k) EXPECT_FALSE(fields[k].empty()) << line;
  }
  EXPECT_EQ(rows, log.size());
}

// A start found by kleiner-fig3c (1240 m^2, one robot) where the robot used to bump into a
// wall finer than its map cells at every step for the whole run (3576 bumps, 3 % explored):
// it now backs off along its trail and explores the building.
TEST(TeamExploration, NoRobotStaysStuckAtAWallFinerThanItsMap) {
  const world::World w = fig3c_world(1240.0);
  ExploreConfig c;
  c.coordination = Coordination::kNone;
  const ExplorationResult r = run_team_exploration(w, c, 8549340458404128310ull);
  EXPECT_TRUE(r.coverage_reached);
  EXPECT_GE(r.robots[0].escapes, 1);
  EXPECT_LT(r.robots[0].bumps, 200);
}

}  // namespace
}  // namespace rfidslam::explore

namespace rfidslam::explore {
namespace {

// The per-robot numbers of a run (robot_metrics, kleiner-fig3c's "<mode>.robot<i>.*"): they add
// up to the run's, say who learnt of another robot when, and which drops lay beside a tag the
// dropper had never read (checked against the dropped tags' positions and times).
TEST(TeamExploration, PerRobotNumbersAddUpAndSayWhoLearntWhatWhen) {
  const world::World w = world::generate_floor_plan({.free_area_m2 = 150.0, .seed = 2});
  for (const Coordination mode : {Coordination::kNone, Coordination::kRfid, Coordination::kFull}) {
    SCOPED_TRACE(std::string(to_string(mode)));
    ExploreConfig c = team_config(3, mode);
    c.magazine_reserve = 0.0;  // fixed spacing: a drop has no tag it knows within 1 m
    const ExplorationResult r = run_team_exploration(w, c, 25);
    ASSERT_EQ(r.robots.size(), 3u);
    double first = 0.0, seen = 0.0, distance = 0.0;
    for (const RobotTrack& t : r.robots) {
      EXPECT_GE(t.seen_m2 + 1e-9, t.explored_m2);
      first += t.explored_m2;
      seen += t.seen_m2;
      distance += t.distance_m;
    }
    EXPECT_NEAR(first, r.explored_m2, 1e-6);
    EXPECT_NEAR(distance, r.distance_m, 1e-6);
    // A cell seen by k >= 2 robots counts k times in the seen sum.
    EXPECT_GE(seen - r.explored_m2 + 1e-6, r.overlap * r.explored_m2);
    EXPECT_EQ(seen - r.explored_m2 > 1e-6, r.overlap > 0.0);
    EXPECT_TRUE(std::isnan(r.robots[0].first_news_s) || mode == Coordination::kRfid);
    if (mode == Coordination::kNone) {
      EXPECT_TRUE(std::isnan(r.robots[1].first_news_s));
    } else if (mode == Coordination::kFull) {
      EXPECT_EQ(r.robots[1].first_news_s, r.robots[1].start_s) << "the map comes at the start";
      EXPECT_EQ(r.robots[2].first_news_s, r.robots[2].start_s);
    } else {
      ASSERT_TRUE(std::isfinite(r.robots[1].first_news_s)) << "it read robot 0's tags";
      EXPECT_GT(r.robots[1].first_news_s, r.robots[1].start_s);
      EXPECT_LE(r.robots[1].first_news_s, r.end_s);
    }
    // Oracle for the drops beside unread tags: with a fixed 1 m spacing a robot drops only with
    // no tag it knows within 1 m, so every drop with an earlier tag within 1 m is one.
    std::vector<int> beside(r.robots.size(), 0);
    for (std::size_t k = 0; k < r.tags.size(); ++k) {
      for (std::size_t j = 0; j < k; ++j) {
        if ((r.tags[j].position - r.tags[k].position).norm() < c.drop_spacing_m) {
          ++beside[r.tags[k].dropper.value];
          break;
        }
      }
    }
    int beside_total = 0;
    for (const RobotTrack& t : r.robots) {
      EXPECT_EQ(t.tags_beside_unread, beside[t.id.value]) << "robot " << t.id.value;
      beside_total += t.tags_beside_unread;
    }
    if (mode == Coordination::kRfid) {
      EXPECT_GT(beside_total, 0) << "the scenario has drops beside unread tags";
    }
    const std::map<std::string, double> m = robot_metrics(r);
    EXPECT_EQ(m.at("robot1.distance_m"), r.robots[1].distance_m);
    EXPECT_EQ(m.at("robot2.seen_m2"), r.robots[2].seen_m2);
    EXPECT_EQ(m.contains("robot1.news_s"), mode != Coordination::kNone);
  }
  // A robot that never started has no numbers.
  ExploreConfig late = team_config(2, Coordination::kRfid);
  late.start_interval_s = 2.0 * late.time_limit_s;
  const std::map<std::string, double> m = robot_metrics(run_team_exploration(w, late, 25));
  EXPECT_TRUE(m.contains("robot0.distance_m"));
  EXPECT_FALSE(m.contains("robot1.distance_m"));
}

}  // namespace
}  // namespace rfidslam::explore
