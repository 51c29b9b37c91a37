// The demo behind `rfidslam demo`: a list of named steps sharing one DemoState. Each step does
// one stage of the mission (make the world, simulate, track, SLAM, explore ...) and adds a
// report section and metrics; run_demo writes DIR/report.html and DIR/metrics.json. To extend
// the demo, write a step function and add it to default_demo_steps().
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rfidslam/core/progress.hpp"
#include "rfidslam/viz/report.hpp"
#include "rfidslam/world/world.hpp"

namespace rfidslam::viz {

struct DemoConfig {
  std::uint64_t seed = 2006;    ///< master seed; every step derives its own streams from it
  double free_area_m2 = 263.0;  ///< generated building (Kleiner's smallest map: 263 m^2)
  int image_width_px = 1000;    ///< width of the map pictures
  /// Throws ConfigError naming the bad fields.
  void validate() const;
};

/// What the steps share. Steps write files into out_dir (a temporary folder until the demo
/// finishes) and reference them in the report by their names relative to it.
struct DemoState {
  DemoConfig config;
  std::filesystem::path out_dir;
  ProgressFn progress = [](std::size_t, std::size_t, std::string_view) {};
  std::optional<world::World> world;
  Report report;
  nlohmann::ordered_json metrics;  ///< written to metrics.json
};

struct DemoStep {
  std::string name;
  std::function<void(DemoState&)> run;
};

/// Generates the building (world::generate_floor_plan) with the demo's seed and area.
void make_world_step(DemoState& state);
/// Draws the world into world.png and adds the "World" section and metrics["world"].
void draw_world_step(DemoState& state);

/// The steps `rfidslam demo` runs, in order.
std::vector<DemoStep> default_demo_steps();

/// What run_demo reports back.
struct DemoSummary {
  std::filesystem::path report;
  std::filesystem::path metrics;
  std::vector<std::pair<std::string, double>> step_seconds;
};

/// Runs the steps and writes report.html and metrics.json into out_dir, which appears only when
/// complete. Refuses (IoError) to replace an existing non-empty folder that holds no
/// metrics.json (i.e. that is not an earlier demo output). Progress: one call per step.
DemoSummary run_demo(const DemoConfig& config,
                     const std::filesystem::path& out_dir,
                     const std::vector<DemoStep>& steps = default_demo_steps(),
                     const ProgressFn& progress = {});

}  // namespace rfidslam::viz
