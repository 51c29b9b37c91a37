#include "rfidslam/viz/demo.hpp"

#include <chrono>
#include <cstdio>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/core/version.hpp"
#include "rfidslam/io/atomic_file.hpp"
#include "rfidslam/viz/map_render.hpp"
#include "rfidslam/world/generator.hpp"
#include "rfidslam/world/queries.hpp"

namespace rfidslam::viz {
namespace {

std::string fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

std::size_t count_material(const world::World& w, world::Material m) {
  std::size_t n = 0;
  for (const world::Material cell : w.materials.data()) n += cell == m ? 1 : 0;
  return n;
}

double slip_area_m2(const world::World& w) {
  std::size_t n = 0;
  for (const std::uint8_t cell : w.slip.data()) n += cell != 0 ? 1 : 0;
  const double r = w.slip.limits().resolution_m();
  return static_cast<double>(n) * r * r;
}

nlohmann::ordered_json world_metrics(const world::World& w) {
  const MapLimits& l = w.materials.limits();
  const double cell_m2 = l.resolution_m() * l.resolution_m();
  nlohmann::ordered_json m;
  m["name"] = w.name;
  m["width_m"] = l.width_m();
  m["height_m"] = l.height_m();
  m["resolution_m"] = l.resolution_m();
  m["free_area_m2"] = world::free_area_m2(w);
  m["glass_area_m2"] = static_cast<double>(count_material(w, world::Material::kGlass)) * cell_m2;
  m["obstacle_area_m2"] =
      static_cast<double>(count_material(w, world::Material::kObstacle)) * cell_m2;
  m["shelf_area_m2"] = static_cast<double>(count_material(w, world::Material::kShelf)) * cell_m2;
  m["slip_area_m2"] = slip_area_m2(w);
  m["uhf_tags"] = w.uhf_tags.size();
  m["hf_tags"] = w.hf_tags.size();
  m["victims"] = w.victims.size();
  return m;
}

Table world_table(const nlohmann::ordered_json& m) {
  Table t{{"quantity", "value"}, {}, "The generated world"};
  t.rows.push_back({"size [m]", fixed(m["width_m"].get<double>(), 1) + " x " +
                                    fixed(m["height_m"].get<double>(), 1)});
  t.rows.push_back(
      {"free area (largest component) [m²]", fixed(m["free_area_m2"].get<double>(), 1)});
  t.rows.push_back({"glass walls [m²]", fixed(m["glass_area_m2"].get<double>(), 2)});
  t.rows.push_back({"low obstacles [m²]", fixed(m["obstacle_area_m2"].get<double>(), 2)});
  t.rows.push_back({"loose ground (slip) [m²]", fixed(m["slip_area_m2"].get<double>(), 2)});
  t.rows.push_back({"UHF tags", std::to_string(m["uhf_tags"].get<std::size_t>())});
  t.rows.push_back({"victims", std::to_string(m["victims"].get<std::size_t>())});
  return t;
}

void require_replaceable(const std::filesystem::path& out_dir) {
  if (!std::filesystem::exists(out_dir)) return;
  const bool empty_dir =
      std::filesystem::is_directory(out_dir) && std::filesystem::is_empty(out_dir);
  if (!empty_dir && !std::filesystem::exists(out_dir / "metrics.json")) {
    throw IoError(
        out_dir.string(), 0, "",
        "exists and is not an earlier demo output (no metrics.json); choose another folder");
  }
}

Section timing_section(const std::vector<std::pair<std::string, double>>& step_seconds) {
  Table t{{"step", "time [s]"}, {}, "Wall-clock time of each step on this machine"};
  for (const auto& [name, seconds] : step_seconds) t.rows.push_back({name, fixed(seconds, 3)});
  return {"Steps", {t}};
}

}  // namespace

void DemoConfig::validate() const {
  std::string bad;
  if (!(free_area_m2 >= 80.0 && free_area_m2 <= 100000.0)) bad += " free_area_m2 (80 .. 100000)";
  if (image_width_px < 200 || image_width_px > 10000) bad += " image_width_px (200 .. 10000)";
  if (!bad.empty()) throw ConfigError("demo config: bad field(s):" + bad);
}

void make_world_step(DemoState& state) {
  world::FloorPlanConfig config;
  config.free_area_m2 = state.config.free_area_m2;
  config.seed = state.config.seed;
  state.world = world::generate_floor_plan(config);
}

void draw_world_step(DemoState& state) {
  if (!state.world) throw std::logic_error("draw_world_step: no world (run make_world_step first)");
  const world::World& w = *state.world;
  MapScene scene;
  scene.title = w.name.empty() ? "world" : w.name;
  add_world(scene, w);
  render_map(scene, state.out_dir / "world.png", {.max_width_px = state.config.image_width_px});
  const nlohmann::ordered_json metrics = world_metrics(w);
  state.metrics["world"] = metrics;
  state.report.sections.push_back(
      {"World",
       {Paragraph{"A building generated for a requested free area of " +
                  fixed(state.config.free_area_m2, 0) + " m² with seed " +
                  std::to_string(state.config.seed) +
                  ": corridors, rooms, glass walls, low obstacles, loose ground, victims and "
                  "UHF tags on the walls."},
        Image{"world.png", "The world: materials, tags and victims"}, world_table(metrics)}});
}

std::vector<DemoStep> default_demo_steps() {
  return {{"make world", make_world_step}, {"draw world", draw_world_step}};
}

DemoSummary run_demo(const DemoConfig& config,
                     const std::filesystem::path& out_dir,
                     const std::vector<DemoStep>& steps,
                     const ProgressFn& progress) {
  config.validate();
  require_replaceable(out_dir);
  if (out_dir.has_parent_path()) std::filesystem::create_directories(out_dir.parent_path());
  io::AtomicDirectory dir(out_dir);
  DemoState state{config, dir.path()};
  if (progress) state.progress = progress;
  state.report.title = "rfidslam demo";
  state.metrics["command"] = "demo";
  state.metrics["version"] = version();
  state.metrics["seed"] = config.seed;
  DemoSummary summary;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    state.progress(i, steps.size(), steps[i].name);
    const auto start = std::chrono::steady_clock::now();
    steps[i].run(state);
    const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
    summary.step_seconds.emplace_back(steps[i].name, took.count());
  }
  state.progress(steps.size(), steps.size(), "done");
  state.report.sections.push_back(timing_section(summary.step_seconds));
  write_report(dir.path() / "report.html", state.report);
  io::write_json(dir.path() / "metrics.json", state.metrics);
  dir.commit();
  summary.report = out_dir / "report.html";
  summary.metrics = out_dir / "metrics.json";
  return summary;
}

}  // namespace rfidslam::viz
