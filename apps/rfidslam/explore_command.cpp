// `rfidslam explore --world W | --generate AREA --robots N --coordination MODE --seed S --out OUT`:
// one team exploration run; writes OUT/metrics.json, coverage.csv, map.png (team map, paths,
// tags, victims) and replay.html (time slider), all at once (OUT appears only when complete).
#include <algorithm>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "rfidslam/explore/fig3c.hpp"
#include "rfidslam/explore/replay.hpp"
#include "rfidslam/io/atomic_file.hpp"
#include "rfidslam/io/world_io.hpp"
#include "rfidslam/viz/map_render.hpp"
#include "rfidslam/viz/map_scene.hpp"
#include "rfidslam/world/generator.hpp"

namespace rfidslam::app {
namespace {

struct ExploreArgs {
  std::string world;
  double generate_m2 = 0.0;
  std::string coordination = "rfid";
  std::uint64_t seed = 1;
  std::string out;
  explore::ExploreConfig config;
};

nlohmann::ordered_json metrics_json(const ExploreArgs& args, const explore::ExplorationResult& r) {
  nlohmann::ordered_json j;
  j["command"] = "explore";
  j["world"] = args.world.empty() ? "generated " + std::to_string(args.generate_m2) + " m2" : args.world;
  j["robots"] = args.config.robots;
  j["coordination"] = args.coordination;
  j["seed"] = args.seed;
  j["metrics"] = explore::summary_metrics(r);
  for (const explore::RobotTrack& t : r.robots) {
    j["per_robot"].push_back({{"id", t.id.value}, {"start_s", t.start_s}, {"distance_m", t.distance_m},
                              {"explored_m2", t.explored_m2}, {"tags_dropped", t.tags_dropped},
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
  for (const explore::CoverageSample& c : r.coverage_over_time) {
    j["explored_over_time"].push_back({c.t_s, c.explored_m2});
  }
  const explore::ExploreConfig& c = args.config;
  j["config"] = {{"time_limit_s", c.time_limit_s}, {"coverage_target", c.coverage_target},
                 {"start_interval_s", c.start_interval_s}, {"beta", c.beta},
                 {"gamma", c.utility.gamma}, {"tau_s", c.utility.tau_s},
                 {"tag_resolution_m", c.memory.resolution_m}, {"epsilon_m", c.memory.epsilon_m},
                 {"map_resolution_m", c.map_resolution_m}, {"laser_beams", c.laser_beams},
                 {"speed_m_s", c.speed_m_s}, {"radio_range_m", c.radio_range_m}};
  return j;
}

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

void run_explore(ExploreArgs& args) {
  if (args.world.empty() == (args.generate_m2 <= 0.0)) {
    throw UsageError("explore: give exactly one of --world and --generate");
  }
  args.config.coordination = explore::parse_coordination(args.coordination);
  const world::World w = args.world.empty() ? explore::fig3c_world(args.generate_m2)
                                            : io::load_world(args.world);
  const explore::ExplorationResult r = explore::run_team_exploration(w, args.config, args.seed);
  io::AtomicDirectory out(args.out);
  io::write_json(out.path() / "metrics.json", metrics_json(args, r));
  std::string csv = "t_s,explored_m2\n";
  for (const explore::CoverageSample& c : r.coverage_over_time) {
    csv += std::to_string(c.t_s) + "," + std::to_string(c.explored_m2) + "\n";
  }
  io::write_file_atomic(out.path() / "coverage.csv", csv);
  render_png(out.path() / "map.png", r, w);
  io::write_file_atomic(out.path() / "replay.html",
                        explore::replay_html(r, "rfidslam explore (" + args.coordination + ")"));
  out.commit();
  std::cout << nlohmann::json(explore::summary_metrics(r)).dump() << '\n';
}

void add_explore_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("explore", "Team exploration coordinated through RFID tags");
  auto args = std::make_shared<ExploreArgs>();
  cmd->add_option("--world", args->world, "world folder or ROS map YAML");
  cmd->add_option("--generate", args->generate_m2, "generate a building of this free area [m^2]");
  cmd->add_option("--robots", args->config.robots, "team size")->capture_default_str();
  cmd->add_option("--coordination", args->coordination, "none, rfid, full or radio")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed of the start positions")->capture_default_str();
  cmd->add_option("--time-limit", args->config.time_limit_s, "[s]")->capture_default_str();
  cmd->add_option("--coverage", args->config.coverage_target, "stop at this explored share")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "output folder")->required();
  cmd->callback([args] { run_explore(*args); });
}

RFIDSLAM_REGISTER_COMMAND("", add_explore_command);

}  // namespace
}  // namespace rfidslam::app
