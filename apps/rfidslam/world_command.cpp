// `rfidslam world generate --area A [--shelves] [--seed S] --out DIR`: writes a generated floor
// plan as a world folder. `rfidslam world info FILE`: sizes and counts of a world folder or of
// a ROS map YAML loaded as a world.
#include <cstdio>
#include <iostream>
#include <memory>

#include "command.hpp"
#include "rfidslam/io/world_io.hpp"
#include "rfidslam/world/generator.hpp"
#include "rfidslam/world/queries.hpp"

namespace rfidslam::app {
namespace {

struct GenerateArgs {
  world::FloorPlanConfig config;
  std::string out;
};

void print_summary(const world::World& w) {
  const world::WorldSummary s = world::summarize(w);
  std::printf("name           %s\n", w.name.c_str());
  std::printf("grid           %d x %d cells at %.3f m (%.1f m^2)\n", s.width, s.height,
              s.resolution_m, s.extent_m2);
  std::printf("free area      %.1f m^2 (largest component; all free cells %.1f m^2)\n",
              s.free_area_m2, s.all_free_m2);
  std::printf("slip zones     %.1f m^2\n", s.slip_area_m2);
  static const char* const kNames[] = {"free", "wall", "glass", "obstacle", "shelf", "unknown"};
  for (std::size_t m = 1; m < s.material_cells.size(); ++m) {
    std::printf("%-14s %zu cells\n", kNames[m], s.material_cells[m]);
  }
  std::printf("uhf tags       %zu\nhf tags        %zu\nvictims        %zu\n", s.uhf_tags,
              s.hf_tags, s.victims);
}

void add_world_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("world", "Generate worlds and describe world files");
  cmd->require_subcommand(1);

  CLI::App* gen = cmd->add_subcommand("generate", "Generate a building floor plan");
  auto args = std::make_shared<GenerateArgs>();
  gen->add_option("--area", args->config.free_area_m2, "free area [m^2]")->required();
  gen->add_flag("--shelves", args->config.shelves, "shelf halls and store rooms (shop)");
  gen->add_option("--seed", args->config.seed, "random seed")->capture_default_str();
  gen->add_option("--out", args->out, "output world folder")->required();
  gen->callback([args] {
    const world::World w = world::generate_floor_plan(args->config);
    io::write_world(args->out, w);
    print_summary(w);
  });

  CLI::App* info = cmd->add_subcommand("info", "Sizes and counts of a world or ROS map");
  auto file = std::make_shared<std::string>();
  info->add_option("file", *file, "world folder, world.yaml, or ROS map YAML")->required();
  info->callback([file] { print_summary(io::load_world(*file)); });
}

RFIDSLAM_REGISTER_COMMAND("", add_world_command);

}  // namespace
}  // namespace rfidslam::app
