// The demo's team exploration step: three rfid robots on the demo building, the run's files in
// exploration/, the report section whose table matches the run, metrics["exploration"], the same
// result for the same seed, and a clear error without the world step.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <variant>

#include "rfidslam/experiments/explore_outputs.hpp"
#include "rfidslam/viz/demo.hpp"

namespace rfidslam::experiments {
namespace {
namespace fs = std::filesystem;

viz::DemoState demo_state(const std::string& name, std::uint64_t seed) {
  viz::DemoState state;
  state.config.seed = seed;
  state.out_dir = fs::temp_directory_path() /
                  ("rfidslam_explore_demo_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(state.out_dir);
  fs::create_directories(state.out_dir);
  viz::make_world_step(state);
  return state;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(ExploreDemoStep, ThreeRfidRobotsExploreTheDemoBuildingAndReportIt) {
  viz::DemoState state = demo_state("a", 2006);
  team_exploration_demo_step(state);
  const fs::path dir = state.out_dir / "exploration";
  for (const char* file : {"metrics.json", "coverage.csv", "map.png", "replay.html"}) {
    ASSERT_TRUE(fs::exists(dir / file)) << file;
    EXPECT_GT(fs::file_size(dir / file), 100u) << file;
  }
  const nlohmann::json file = nlohmann::json::parse(read_text(dir / "metrics.json"));
  EXPECT_EQ(file["robots"], 3);
  EXPECT_EQ(file["coordination"], "rfid");

  // metrics["exploration"] is the run's summary, the same as in the file.
  const nlohmann::ordered_json& m = state.metrics.at("exploration");
  EXPECT_EQ(nlohmann::json(m), file["metrics"]);
  EXPECT_GE(m.at("coverage").get<double>(), 0.95 - 1e-9) << "reaches the coverage target";
  EXPECT_GT(m.at("score").get<double>(), 0.5);
  EXPECT_GT(m.at("tags").get<double>(), 0.0);
  EXPECT_GT(m.at("tag_transactions").get<double>(), m.at("tags").get<double>())
      << "tags were read by passing robots, not only written when dropped";
  EXPECT_NEAR(m.at("explored_m2").get<double>() / m.at("distance_m").get<double>(),
              m.at("score").get<double>(), 1e-9);

  // The report section: a table row per robot plus the team row, whose numbers are the run's.
  ASSERT_EQ(state.report.sections.size(), 1u);
  const viz::Section& section = state.report.sections.back();
  EXPECT_NE(section.heading.find("Team exploration"), std::string::npos);
  const viz::Table* table = nullptr;
  bool image = false;
  for (const viz::Block& b : section.blocks) {
    if (const auto* t = std::get_if<viz::Table>(&b)) table = t;
    if (const auto* i = std::get_if<viz::Image>(&b)) {
      image = true;
      EXPECT_TRUE(fs::exists(state.out_dir / i->relative_path)) << i->relative_path;
    }
  }
  EXPECT_TRUE(image);
  ASSERT_NE(table, nullptr);
  ASSERT_EQ(table->rows.size(), 4u);
  EXPECT_EQ(table->rows[1][1], "30") << "robots start 30 s apart";
  EXPECT_EQ(table->rows[3][0], "team");
  EXPECT_NEAR(std::stod(table->rows[3][2]), m.at("distance_m").get<double>(), 0.05);
  EXPECT_EQ(std::stod(table->rows[3][4]), m.at("tags").get<double>());

  // Same seed, same run; another seed, other starts.
  viz::DemoState again = demo_state("b", 2006);
  team_exploration_demo_step(again);
  EXPECT_EQ(again.metrics.at("exploration"), m);
  viz::DemoState other = demo_state("c", 7);
  team_exploration_demo_step(other);
  EXPECT_NE(other.metrics.at("exploration").at("distance_m"), m.at("distance_m"));
  for (const viz::DemoState* s : {&state, &again, &other}) fs::remove_all(s->out_dir);
}

TEST(ExploreDemoStep, NeedsTheWorldStep) {
  viz::DemoState state;
  state.out_dir = fs::temp_directory_path();
  EXPECT_THROW(team_exploration_demo_step(state), std::logic_error);
}

}  // namespace
}  // namespace rfidslam::experiments
