// Fig. 3c runs and the summary numbers of an exploration run.
#include "rfidslam/explore/fig3c.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "rfidslam/world/generator.hpp"

namespace rfidslam::explore {

world::World fig3c_world(double free_area_m2) {
  world::FloorPlanConfig plan;
  plan.free_area_m2 = free_area_m2;
  plan.seed = 1;
  return world::generate_floor_plan(plan);
}

ExploreConfig fig3c_config() {
  ExploreConfig config;
  config.time_limit_s = 3600.0;
  config.magazine_reserve = 0.0;
  return config;
}

std::map<std::string, double> summary_metrics(const ExplorationResult& r) {
  std::map<std::string, double> m;
  m["score"] = r.score;
  m["explored_m2"] = r.explored_m2;
  m["free_area_m2"] = r.free_area_m2;
  m["coverage"] = r.coverage;
  m["distance_m"] = r.distance_m;
  m["overlap"] = r.overlap;
  m["end_s"] = r.end_s;
  m["coverage_reached"] = r.coverage_reached ? 1.0 : 0.0;
  m["victims"] = static_cast<double>(r.victim_count);
  m["victims_found"] = static_cast<double>(r.victims_found.size());
  double first_victim = std::numeric_limits<double>::quiet_NaN();
  for (const FoundVictim& v : r.victims_found) {
    first_victim = std::isnan(first_victim) ? v.t_s : std::min(first_victim, v.t_s);
  }
  if (!std::isnan(first_victim)) m["first_victim_s"] = first_victim;
  m["tags"] = static_cast<double>(r.tags.size());
  m["tag_transactions"] = static_cast<double>(r.tag_traffic.transactions);
  m["partial_writes"] = static_cast<double>(r.tag_traffic.partial_writes);
  m["rejected_tags"] = static_cast<double>(r.tag_traffic.decoded.rejected());
  m["plans"] = static_cast<double>(r.plans);
  double timeouts = 0.0, bumps = 0.0, escapes = 0.0, idle = 0.0;
  for (const RobotTrack& t : r.robots) {
    timeouts += t.timeouts;
    bumps += t.bumps;
    escapes += t.escapes;
    idle += t.idle_s;
  }
  m["timeouts"] = timeouts;
  m["bumps"] = bumps;
  m["escapes"] = escapes;
  m["idle_s"] = idle;
  return m;
}

std::map<std::string, double> robot_metrics(const ExplorationResult& r) {
  std::map<std::string, double> m;
  for (const RobotTrack& t : r.robots) {
    if (t.path.empty()) continue;  // the run ended before this robot's start
    const std::string robot = "robot" + std::to_string(t.id.value) + ".";
    m[robot + "distance_m"] = t.distance_m;
    m[robot + "new_m2"] = t.explored_m2;
    m[robot + "seen_m2"] = t.seen_m2;
    m[robot + "tags"] = t.tags_dropped;
    m[robot + "tags_beside_unread"] = t.tags_beside_unread;
    if (std::isfinite(t.first_news_s)) m[robot + "news_s"] = t.first_news_s - t.start_s;
    if (std::isfinite(t.coarse_read_m2)) m[robot + "coarse_read_m2"] = t.coarse_read_m2;
  }
  return m;
}

std::map<std::string, double> run_fig3c(const world::World& world,
                                        int robots,
                                        Coordination mode,
                                        std::uint64_t seed,
                                        const ExploreConfig& base) {
  return run_fig3c(world, make_exploration_site(world, base), robots, mode, seed, base);
}

std::map<std::string, double> run_fig3c(const world::World& world,
                                        const ExplorationSite& site,
                                        int robots,
                                        Coordination mode,
                                        std::uint64_t seed,
                                        const ExploreConfig& base) {
  ExploreConfig config = base;
  config.robots = robots;
  config.coordination = mode;
  const ExplorationResult result = run_team_exploration(world, site, config, seed);
  std::map<std::string, double> m = summary_metrics(result);
  m.merge(robot_metrics(result));
  return m;
}

}  // namespace rfidslam::explore
