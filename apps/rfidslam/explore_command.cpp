// `rfidslam explore --world W | --generate AREA --robots N --coordination MODE --seed S --out OUT`:
// one team exploration run; writes OUT/metrics.json, coverage.csv, map.png (team map, paths,
// tags, victims) and replay.html (time slider), all at once (OUT appears only when complete);
// with --plan-log FILE also every target selection as CSV (explore/plan_log.hpp).
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "rfidslam/core/errors.hpp"
#include "rfidslam/experiments/explore_outputs.hpp"
#include "rfidslam/explore/fig3c.hpp"
#include "rfidslam/io/atomic_file.hpp"
#include "rfidslam/io/world_io.hpp"

namespace rfidslam::app {
namespace {

struct ExploreArgs {
  std::string world;
  double generate_m2 = 0.0;
  std::string coordination = "rfid";
  std::uint64_t seed = 1;
  std::string out;
  std::string plan_log;
  std::string utility_variant = "default";
  explore::ExploreConfig config;
};

/// Fails before the run when FILE cannot be written (its folder is missing, or it is one).
void check_plan_log_path(const std::filesystem::path& file) {
  const std::filesystem::path folder = file.parent_path().empty() ? "." : file.parent_path();
  if (!std::filesystem::is_directory(folder) || std::filesystem::is_directory(file)) {
    throw IoError(file.string(), 0, "--plan-log",
                  "cannot write here (the folder does not exist, or the path is a folder)");
  }
}

void run_explore(ExploreArgs& args) {
  if (args.world.empty() == (args.generate_m2 <= 0.0)) {
    throw UsageError("explore: give exactly one of --world and --generate");
  }
  args.config.coordination = explore::parse_coordination(args.coordination);
  args.config.utility.variant = explore::parse_utility_variant(args.utility_variant);
  const world::World w = args.world.empty() ? explore::fig3c_world(args.generate_m2)
                                            : io::load_world(args.world);
  if (!args.plan_log.empty()) check_plan_log_path(args.plan_log);
  std::vector<explore::PlanRecord> plans;
  const explore::ExplorationResult r = explore::run_team_exploration(
      w, args.config, args.seed, args.plan_log.empty() ? nullptr : &plans);
  io::AtomicDirectory out(args.out);
  experiments::write_exploration_outputs(
      out.path(),
      {args.world.empty() ? "generated " + std::to_string(args.generate_m2) + " m2" : args.world,
       args.config, args.seed},
      r, w);
  if (!args.plan_log.empty()) io::write_file_atomic(args.plan_log, explore::plan_log_csv(plans));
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
  cmd->add_option("--gamma", args->config.utility.gamma, "weight of others' visits in U(f)")
      ->capture_default_str();
  cmd->add_option("--tau", args->config.utility.tau_s, "age at which a visit weighs 1/e [s]")
      ->capture_default_str();
  cmd->add_option("--tag-spacing", args->config.drop_spacing_m,
                  "drop a tag when no known tag is this close [m]")
      ->capture_default_str();
  cmd->add_option("--tags", args->config.tags_per_robot, "tags in each robot's magazine")
      ->capture_default_str();
  cmd->add_option("--magazine-reserve", args->config.magazine_reserve,
                  "with fewer than this share of the magazine left the spacing grows; 0: fixed")
      ->capture_default_str();
  cmd->add_option("--k-radius", args->config.utility.k_radius_m,
                  "k(f) = 1 when a frontier of others is this close [m]; 0: no k(f)")
      ->capture_default_str();
  cmd->add_option("--utility-variant", args->utility_variant,
                  "form of the visit penalty in U(f): default, saturate, open_ignores_past, "
                  "unseen_only, line_of_sight, count_place_once, skip_own_places (all but the "
                  "default measured worse: docs/exploration.md)")
      ->capture_default_str();
  cmd->add_option("--inflated-cost", args->config.inflated_cost,
                  "planner cost multiplier beside a wall; inf: hard inflation (session 2)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "output folder")->required();
  cmd->add_option("--plan-log", args->plan_log,
                  "write every target selection (utility terms, cost, runner-up) to this CSV");
  cmd->callback([args] { run_explore(*args); });
}

RFIDSLAM_REGISTER_COMMAND("", add_explore_command);

}  // namespace
}  // namespace rfidslam::app
