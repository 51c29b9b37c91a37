// Files of a team exploration run and the demo's team exploration step.
#include "rfidslam/experiments/explore_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "rfidslam/core/random.hpp"
#include "rfidslam/explore/fig3c.hpp"
#include "rfidslam/explore/replay.hpp"
#include "rfidslam/io/atomic_file.hpp"
#include "rfidslam/viz/map_render.hpp"
#include "rfidslam/viz/map_scene.hpp"

namespace rfidslam::experiments {
namespace {

void render_png(const std::filesystem::path& path, const explore::ExplorationResult& r,
                const world::World& w) {
  viz::MapScene scene;
  scene.title = "Team exploration: " + std::to_string(r.robots.size()) + " robots";
  scene.background = viz::occupancy_background(r.team_map);
  for (std::size_t i = 0; i < r.robots.size(); ++i) {
    scene.trajectories.push_back(viz::trajectory_polyline("robot " + std::to_string(i),
                                                          r.robots[i].path, viz::palette_color(i)));
  }
  viz::PointSet tags{"dropped HF tags", {}, viz::rgb(0, 0, 0), viz::Marker::kSquare, 5.0};
  for (const explore::DroppedTag& t : r.tags) tags.points.push_back({t.position, {}, ""});
  viz::PointSet found{"victims found", {}, viz::rgb(220, 0, 0), viz::Marker::kCross, 10.0};
  for (const explore::FoundVictim& v : r.victims_found) found.points.push_back({v.position, {}, ""});
  viz::PointSet missed{"victims missed", {}, viz::rgb(120, 120, 120), viz::Marker::kCross, 10.0};
  for (const world::Victim& v : w.victims) {
    if (std::none_of(r.victims_found.begin(), r.victims_found.end(),
                     [&](const explore::FoundVictim& f) { return f.id == v.id; })) {
      missed.points.push_back({v.position, {}, ""});
    }
  }
  scene.points = {tags, found, missed};
  viz::render_map(scene, path, viz::MapRenderOptions{.max_width_px = 1200, .labels = false});
}

std::string fixed(double value, int decimals) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

}  // namespace

nlohmann::ordered_json exploration_metrics(const ExploreRunInfo& info,
                                           const explore::ExplorationResult& r) {
  const explore::ExploreConfig& c = info.config;
  nlohmann::ordered_json j;
  j["command"] = "explore";
  j["world"] = info.world;
  j["robots"] = c.robots;
  j["coordination"] = explore::to_string(c.coordination);
  j["seed"] = info.seed;
  j["metrics"] = explore::summary_metrics(r);
  for (const explore::RobotTrack& t : r.robots) {
    j["per_robot"].push_back({{"id", t.id.value}, {"start_s", t.start_s}, {"distance_m", t.distance_m},
                              {"explored_m2", t.explored_m2}, {"seen_m2", t.seen_m2},
                              {"first_news_s", std::isfinite(t.first_news_s)
                                                   ? nlohmann::ordered_json(t.first_news_s)
                                                   : nlohmann::ordered_json(nullptr)},
                              {"tags_dropped", t.tags_dropped},
                              {"tags_beside_unread", t.tags_beside_unread},
                              {"tag_reads", t.tag_reads}, {"plans", t.plans}, {"timeouts", t.timeouts},
                              {"bumps", t.bumps}, {"escapes", t.escapes},
                              {"stuck", t.stuck}, {"blacklisted", t.blacklisted}, {"idle_s", t.idle_s}});
  }
  j["victims_found"] = nlohmann::ordered_json::array();
  for (const explore::FoundVictim& v : r.victims_found) {
    j["victims_found"].push_back({{"id", v.id}, {"t_s", v.t_s}, {"robot", v.robot.value}});
  }
  for (std::size_t s = 0; s < explore::kDecodeStatusCount; ++s) {
    const auto status = static_cast<explore::DecodeStatus>(s);
    j["tag_reads_by_status"][std::string(explore::to_string(status))] = r.tag_traffic.decoded[status];
  }
  for (const explore::CoverageSample& sample : r.coverage_over_time) {
    j["explored_over_time"].push_back({sample.t_s, sample.explored_m2});
  }
  j["config"] = {{"time_limit_s", c.time_limit_s}, {"coverage_target", c.coverage_target},
                 {"start_interval_s", c.start_interval_s}, {"beta", c.beta},
                 {"gamma", c.utility.gamma}, {"tau_s", c.utility.tau_s},
                 {"tag_resolution_m", c.memory.resolution_m}, {"epsilon_m", c.memory.epsilon_m},
                 {"map_resolution_m", c.map_resolution_m}, {"laser_beams", c.laser_beams},
                 {"speed_m_s", c.speed_m_s}, {"radio_range_m", c.radio_range_m},
                 {"inflated_cost", std::isfinite(c.inflated_cost)
                                       ? nlohmann::ordered_json(c.inflated_cost)
                                       : nlohmann::ordered_json("inf")}};
  return j;
}

nlohmann::ordered_json write_exploration_outputs(const std::filesystem::path& dir,
                                                 const ExploreRunInfo& info,
                                                 const explore::ExplorationResult& r,
                                                 const world::World& world) {
  nlohmann::ordered_json metrics = exploration_metrics(info, r);
  io::write_json(dir / "metrics.json", metrics);
  std::string csv = "t_s,explored_m2\n";
  for (const explore::CoverageSample& c : r.coverage_over_time) {
    csv += std::to_string(c.t_s) + "," + std::to_string(c.explored_m2) + "\n";
  }
  io::write_file_atomic(dir / "coverage.csv", csv);
  render_png(dir / "map.png", r, world);
  const std::string mode(explore::to_string(info.config.coordination));
  io::write_file_atomic(dir / "replay.html",
                        explore::replay_html(r, "rfidslam explore (" + mode + ")"));
  return metrics;
}

void team_exploration_demo_step(viz::DemoState& state) {
  if (!state.world) throw std::logic_error("team_exploration_demo_step needs the world step first");
  ExploreRunInfo info{state.world->name.empty() ? "demo building" : state.world->name, {},
                      derive_seed(state.config.seed, "demo.exploration")};
  info.config.robots = 3;
  info.config.coordination = explore::Coordination::kRfid;
  info.config.start_interval_s = 30.0;
  const explore::ExplorationResult r =
      explore::run_team_exploration(*state.world, info.config, info.seed);
  const std::filesystem::path dir = state.out_dir / "exploration";
  std::filesystem::create_directories(dir);
  nlohmann::ordered_json metrics = write_exploration_outputs(dir, info, r, *state.world);
  state.metrics["exploration"] = metrics["metrics"];

  viz::Section section{"Team exploration through RFID tags (Kleiner 2006, Section V)", {}};
  section.blocks.push_back(viz::Paragraph{
      "Three robots started " + fixed(info.config.start_interval_s, 0) +
      " s apart at random free positions and explored the building without radio: each "
      "mapped with its laser, chose frontier targets by utility minus travel cost, dropped " +
      std::to_string(r.tags.size()) + " HF tags and coordinated only through the tags' "
      "memory (visited places and frontiers, read and rewritten when passing, " +
      std::to_string(r.tag_traffic.transactions) + " transactions)."});
  std::vector<std::vector<std::string>> rows;
  for (const explore::RobotTrack& t : r.robots) {
    rows.push_back({std::to_string(t.id.value), fixed(t.start_s, 0), fixed(t.distance_m, 1),
                    fixed(t.explored_m2, 1), std::to_string(t.tags_dropped),
                    std::to_string(t.tag_reads)});
  }
  rows.push_back({"team", "", fixed(r.distance_m, 1), fixed(r.explored_m2, 1),
                  std::to_string(r.tags.size()), std::to_string(r.tag_traffic.transactions)});
  section.blocks.push_back(viz::Table{
      {"robot", "start [s]", "distance [m]", "explored first [m^2]", "tags dropped", "tag reads"},
      rows,
      "Explored " + fixed(100.0 * r.coverage, 1) + " % of " + fixed(r.free_area_m2, 0) +
          " m^2 in " + fixed(r.end_s, 0) + " s; exploration score " + fixed(r.score, 3) +
          " m^2/m; overlap " + fixed(100.0 * r.overlap, 1) + " %; victims found " +
          std::to_string(r.victims_found.size()) + " of " + std::to_string(r.victim_count) +
          ". Replay: exploration/replay.html."});
  section.blocks.push_back(viz::Image{"exploration/map.png",
                                      "Team map, the robots' paths and the dropped tags"});
  state.report.sections.push_back(std::move(section));
}

}  // namespace rfidslam::experiments
