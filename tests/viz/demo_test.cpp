#include "rfidslam/viz/demo.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "rfidslam/core/angle.hpp"
#include "rfidslam/core/errors.hpp"
#include "rfidslam/world/queries.hpp"
#include "viz_test_support.hpp"

namespace rfidslam::viz {
namespace {

using testing::read_file;
using testing::TempDir;

// A 6 m x 4 m room with a glass pane, one tag and one victim: quick to draw.
void tiny_world_step(DemoState& state) {
  world::World w;
  w.name = "tiny";
  w.materials =
      GridMap<world::Material>(MapLimits(0.1, Vec2::Zero(), 60, 40), world::Material::kFree);
  for (int x = 0; x < 60; ++x)
    w.materials.at({x, 0}) = w.materials.at({x, 39}) = world::Material::kWall;
  for (int y = 10; y < 20; ++y) w.materials.at({30, y}) = world::Material::kGlass;
  w.slip = GridMap<std::uint8_t>(w.materials.limits(), 0);
  w.uhf_tags.push_back({TagId{1}, Vec2(1.0, 0.2), kPi / 2});
  w.victims.push_back({1, Vec2(5.0, 3.0)});
  state.world = w;
}

TEST(RunDemo, RunsStepsInOrderAndWritesReportAndMetrics) {
  const TempDir dir;
  std::vector<std::string> progress;
  const std::vector<DemoStep> steps{{"tiny world", tiny_world_step},
                                    {"draw world", draw_world_step}};
  const DemoSummary summary = run_demo(
      DemoConfig{.image_width_px = 400}, dir / "out", steps,
      [&](std::size_t, std::size_t, std::string_view what) { progress.emplace_back(what); });
  EXPECT_EQ(progress, (std::vector<std::string>{"tiny world", "draw world", "done"}));
  ASSERT_EQ(summary.step_seconds.size(), 2u);
  const std::string html = read_file(summary.report);
  EXPECT_NE(html.find("<h2>World</h2>"), std::string::npos);
  EXPECT_NE(html.find("<img src=\"world.png\""), std::string::npos);
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "out" / "world.png"));
  const auto metrics = nlohmann::json::parse(read_file(summary.metrics));
  EXPECT_EQ(metrics["command"], "demo");
  EXPECT_EQ(metrics["world"]["uhf_tags"], 1);
  EXPECT_NEAR(metrics["world"]["glass_area_m2"].get<double>(), 0.1, 1e-9);
}

TEST(RunDemo, ReplacesEarlierOutputButNotOtherFolders) {
  const TempDir dir;
  const std::vector<DemoStep> steps{{"tiny world", tiny_world_step},
                                    {"draw world", draw_world_step}};
  run_demo(DemoConfig{.image_width_px = 400}, dir / "out", steps);
  run_demo(DemoConfig{.image_width_px = 400}, dir / "out", steps);  // an earlier demo: replaced
  std::filesystem::create_directories(dir / "mine");
  std::ofstream(dir / "mine" / "thesis.tex") << "keep";
  EXPECT_THROW(run_demo(DemoConfig{}, dir / "mine", steps), IoError);
  EXPECT_EQ(read_file(dir / "mine" / "thesis.tex"), "keep");
}

TEST(RunDemo, FailingStepLeavesNoOutput) {
  const TempDir dir;
  const std::vector<DemoStep> steps{{"tiny world", tiny_world_step},
                                    {"fail", [](DemoState&) { throw std::runtime_error("boom"); }}};
  EXPECT_THROW(run_demo(DemoConfig{}, dir / "out", steps), std::runtime_error);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(DemoConfig, ValidateNamesBadFields) {
  try {
    DemoConfig{.free_area_m2 = -1.0, .image_width_px = 5}.validate();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("free_area_m2"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("image_width_px"), std::string::npos);
  }
}

TEST(MakeWorldStep, GeneratesTheRequestedArea) {
  DemoState state;
  state.config.free_area_m2 = 100.0;
  make_world_step(state);
  ASSERT_TRUE(state.world.has_value());
  EXPECT_NEAR(world::free_area_m2(*state.world), 100.0, 5.0);  // the generator's promise
}

}  // namespace
}  // namespace rfidslam::viz
