// `rfidslam simulate --world W|--generate AREA [--shelves] [--robot CONFIG|--preset NAME]
//  [--path P] [--tour-length M] [--coverage] [--robots N] [--stagger S] [--seed N]
//  [--world-seed N] --out RUN`: simulates robots in a world and writes one run folder per robot
// (RUN itself for one robot, RUN/robot_<i> for several). Same arguments, identical files.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "command.hpp"
#include "rfidslam/io/run_io.hpp"
#include "rfidslam/io/sim_config_io.hpp"
#include "rfidslam/io/world_io.hpp"
#include "rfidslam/sim/scenario.hpp"
#include "rfidslam/world/generator.hpp"

namespace rfidslam::app {
namespace {

struct SimulateArgs {
  std::string world;
  double generate_m2 = 0.0;
  bool shelves = false;
  std::string robot;
  std::string preset = "default";
  std::string path;
  double tour_length_m = 150.0;
  bool coverage = false;
  int robots = 1;
  double stagger_s = 0.0;
  std::uint64_t seed = 1;
  std::uint64_t world_seed = 1;
  std::string out;
};

world::World load_or_generate(const SimulateArgs& args, std::string& description) {
  if (!args.world.empty()) {
    description = args.world;
    return io::load_world(args.world);
  }
  world::FloorPlanConfig plan;
  plan.free_area_m2 = args.generate_m2;
  plan.shelves = args.shelves;
  plan.seed = args.world_seed;
  plan.validate();
  description = "generated: free_area_m2=" + std::to_string(args.generate_m2) +
                " shelves=" + (args.shelves ? "true" : "false") +
                " seed=" + std::to_string(args.world_seed);
  return world::generate_floor_plan(plan);
}

void run_simulate(const SimulateArgs& args) {
  if (args.world.empty() == (args.generate_m2 <= 0.0)) {
    throw UsageError("give exactly one of --world FILE and --generate AREA");
  }
  const sim::RobotConfig robot =
      args.robot.empty() ? sim::robot_preset(args.preset) : io::load_robot_config(args.robot);
  sim::ScenarioConfig scenario;
  scenario.seed = args.seed;
  scenario.robots = args.robots;
  scenario.stagger_s = args.stagger_s;
  scenario.coverage = args.coverage;
  scenario.tour.length_m = args.tour_length_m;
  if (!args.path.empty()) scenario.waypoints = io::read_waypoints(args.path);
  std::string description;
  const world::World world = load_or_generate(args, description);
  std::vector<Run> runs = sim::simulate_scenario(world, robot, scenario);
  const std::filesystem::path out(args.out);
  if (runs.size() > 1) std::filesystem::create_directories(out);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    runs[i].info.world = description;
    runs[i].info.parameters["robot_config"] = io::robot_config_yaml(robot);
    const std::filesystem::path dir = runs.size() == 1 ? out : out / ("robot_" + std::to_string(i));
    io::write_run(dir, runs[i]);
    std::cout << dir.string() << ": " << runs[i].truth.size() << " poses, " << runs[i].scans.size()
              << " scans, " << runs[i].uhf_inquiries.size() << " UHF inquiries, "
              << runs[i].hf_drops.size() << " HF drops\n";
  }
}

void add_simulate_command(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand("simulate", "Simulate robots in a world and write runs");
  cmd->add_option("--world", args->world, "World folder, world.yaml or ROS map YAML");
  cmd->add_option("--generate", args->generate_m2, "Generate a floor plan of this free area [m^2]");
  cmd->add_flag("--shelves", args->shelves, "Generated plan with shelf aisles");
  cmd->add_option("--world-seed", args->world_seed, "Seed of the generated world")
      ->capture_default_str();
  cmd->add_option("--robot", args->robot, "Robot config YAML (see config/robot_*.yaml)");
  cmd->add_option("--preset", args->preset,
                  "Robot preset: default, kleiner, vorst, clean, "
                  "low, medium, high, bad")
      ->capture_default_str();
  cmd->add_option("--path", args->path, "Waypoint file (x y per line) instead of a tour");
  cmd->add_option("--tour-length", args->tour_length_m, "Random tour length [m]")
      ->capture_default_str();
  cmd->add_flag("--coverage", args->coverage, "Search tour covering the free space");
  cmd->add_option("--robots", args->robots, "Number of robots")->capture_default_str();
  cmd->add_option("--stagger", args->stagger_s, "Start robot i at i * S seconds")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Master seed")->capture_default_str();
  cmd->add_option("--out", args->out, "Output run folder")->required();
  cmd->callback([args] { run_simulate(*args); });
}

}  // namespace

RFIDSLAM_REGISTER_COMMAND("", add_simulate_command);

}  // namespace rfidslam::app
