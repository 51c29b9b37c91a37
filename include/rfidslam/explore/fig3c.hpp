// Kleiner's Fig. 3c as library calls: the three generated buildings (263, 589, 1240 m^2),
// one run of a (map, team size, coordination) cell returning named numbers, and the summary
// numbers of any run (also written by `rfidslam explore` into metrics.json).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "rfidslam/explore/explore_config.hpp"
#include "rfidslam/explore/team_exploration.hpp"
#include "rfidslam/world/world.hpp"

namespace rfidslam::explore {

/// The paper's building sizes [m^2].
inline const std::vector<double> kFig3cAreasM2{263.0, 589.0, 1240.0};

/// The generated building of a Fig. 3c map: one fixed building per area (seed 1), so that
/// runs differ only in the robots' start positions, as in the paper.
world::World fig3c_world(double free_area_m2);

/// The settings of a Fig. 3c run: ExploreConfig{} with a time limit of 3600 s, so that runs
/// end at the coverage target and the score compares whole explorations (with 1800 s, teams of
/// two on Willow Garage stopped short in up to a quarter of the runs; one robot there needs
/// 1600-2400 s), and a fixed tag spacing (magazine_reserve 0): the Fig. 3c numbers since session
/// 4 were measured so, and rationing the magazine did not change the score where it runs out
/// (kleiner-fig3c-utility, session 5: docs/exploration.md).
ExploreConfig fig3c_config();

/// Named numbers of a run: score, explored_m2, coverage, distance_m, overlap, end_s,
/// coverage_reached, victims_found, first_victim_s, tags, tag_transactions, partial_writes,
/// rejected_tags, plans, timeouts, bumps, escapes, idle_s.
std::map<std::string, double> summary_metrics(const ExplorationResult& result);

/// Per robot that started (robot i: "robot<i>.<name>"): distance_m, new_m2 (area its laser saw
/// first), seen_m2 (area its laser added to its own map), news_s (from its start until it first learnt of
/// another robot; absent when it never did), tags (dropped) and tags_beside_unread (dropped
/// within the spacing of a tag it had never read) and, with coarse maps on the tags,
/// coarse_read_m2 (RobotTrack), for telling where a mode's score is lost.
std::map<std::string, double> robot_metrics(const ExplorationResult& result);

/// One run of a Fig. 3c cell: `robots` robots with coordination `mode` on `world`, start
/// positions from `seed`; `base` supplies every other parameter. summary_metrics and
/// robot_metrics.
std::map<std::string, double> run_fig3c(const world::World& world,
                                        int robots,
                                        Coordination mode,
                                        std::uint64_t seed,
                                        const ExploreConfig& base = fig3c_config());
/// The same on a site made beforehand by make_exploration_site(world, base) (same result).
std::map<std::string, double> run_fig3c(const world::World& world,
                                        const ExplorationSite& site,
                                        int robots,
                                        Coordination mode,
                                        std::uint64_t seed,
                                        const ExploreConfig& base = fig3c_config());

}  // namespace rfidslam::explore
