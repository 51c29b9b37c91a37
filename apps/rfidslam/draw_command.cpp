// `rfidslam draw [MAP] [--world] [--trajectory T.tum ...] [--graph G.g2o] --out OUT.png|.svg`:
// draws a ROS map (or, with --world, a world folder's materials, tags and victims) with
// trajectories and a pose graph on top, with scale bar and legend.
#include <memory>

#include "command.hpp"
#include "rfidslam/io/graph_io.hpp"
#include "rfidslam/io/map_io.hpp"
#include "rfidslam/io/tum_io.hpp"
#include "rfidslam/io/world_io.hpp"
#include "rfidslam/viz/map_render.hpp"

namespace rfidslam::app {
namespace {

struct DrawArgs {
  std::string map;
  bool world = false;
  std::vector<std::string> trajectories;
  std::string graph;
  std::string title;
  std::string out;
  int width_px = 1000;
};

viz::MapScene scene_of(const DrawArgs& args) {
  if (args.map.empty() && args.trajectories.empty() && args.graph.empty()) {
    throw UsageError("draw: nothing to draw; give a MAP, --trajectory or --graph");
  }
  viz::MapScene scene;
  scene.title = args.title;
  if (args.world && args.map.empty()) throw UsageError("draw: --world needs a MAP (world folder)");
  if (args.world) {
    viz::add_world(scene, io::load_world(args.map));
  } else if (!args.map.empty()) {
    scene.background = viz::occupancy_background(io::read_map(args.map).grid);
  }
  if (!args.graph.empty()) viz::add_graph(scene, io::read_graph(args.graph));
  for (const std::string& path : args.trajectories) {
    const std::filesystem::path p(path);
    scene.trajectories.push_back(viz::trajectory_polyline(
        p.stem().string(), io::read_tum(p), viz::palette_color(scene.trajectories.size())));
  }
  return scene;
}

void add_draw_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("draw", "Draw a map with trajectories and graphs to PNG/SVG");
  auto args = std::make_shared<DrawArgs>();
  cmd->add_option("map", args->map, "ROS map_server YAML, or a world folder with --world");
  cmd->add_flag("--world", args->world,
                "MAP is a world (folder or world.yaml): draw materials, "
                "tags and victims");
  cmd->add_option("--trajectory", args->trajectories, "TUM trajectory file (repeatable)");
  cmd->add_option("--graph", args->graph, "pose graph (g2o, TORO or GTSAM text)");
  cmd->add_option("--title", args->title, "title above the map");
  cmd->add_option("--width", args->width_px, "image width [px]")->capture_default_str();
  cmd->add_option("--out", args->out, "output image, .png or .svg")->required();
  cmd->callback([args] {
    if (args->width_px < 100) throw UsageError("draw: --width must be at least 100 px");
    viz::render_map(scene_of(*args), args->out, {.max_width_px = args->width_px});
  });
}

RFIDSLAM_REGISTER_COMMAND("", add_draw_command);

}  // namespace
}  // namespace rfidslam::app
