// Robot config YAML and waypoint files: presets, overrides, round trip, clear errors.
#include "rfidslam/io/sim_config_io.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/run_io.hpp"
#include "rfidslam/io/text_reader.hpp"
#include "rfidslam/sim/scenario.hpp"
#include "rfidslam/world/generator.hpp"

namespace rfidslam::io {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    parse_robot_config(yaml, "robot.yaml");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(RobotConfigYaml, PresetPlusOverrides) {
  const sim::RobotConfig r = parse_robot_config(
      "preset: vorst\nnoise_level: bad\nlaser:\n  max_range_m: 5.5\nuhf:\n  power_dbm: 18\n"
      "  model:\n    rounds: 3\n",
      "robot.yaml");
  EXPECT_EQ(r.name, "vorst");
  EXPECT_FALSE(r.hf.enabled);
  EXPECT_EQ(r.laser.max_range_m, 5.5);
  EXPECT_EQ(r.uhf.power_dbm, 18.0);
  EXPECT_EQ(r.uhf.model.rounds, 3);
  EXPECT_EQ(r.encoders.noise.wheel_sigma_m,
            sim::odometry_noise(sim::OdometryNoiseLevel::kBad).wheel_sigma_m);
}

TEST(RobotConfigYaml, RoundTripsEveryField) {
  sim::RobotConfig r = sim::robot_preset("kleiner");
  r.laser.T_robot_laser = Pose2(0.1, -0.02, 0.3);
  r.uhf.T_robot_antennas = {Pose2(1, 2, 0.5)};
  r.uhf.model.wall_loss_db = 7.25;
  r.dropper.magazine = 42;
  const sim::RobotConfig back = parse_robot_config(robot_config_yaml(r), "round.yaml");
  EXPECT_EQ(robot_config_yaml(back), robot_config_yaml(r));
  EXPECT_EQ(back.dropper.magazine, 42);
  EXPECT_EQ(back.uhf.model.wall_loss_db, 7.25);
  EXPECT_EQ(back.uhf.T_robot_antennas.size(), 1U);
}

TEST(RobotConfigYaml, ErrorsNameFileLineAndField) {
  EXPECT_NE(error_of("laser:\n  beems: 3\n").find("laser.beems"), std::string::npos);
  EXPECT_NE(error_of("laser:\n  beems: 3\n").find("robot.yaml:2"), std::string::npos)
      << error_of("laser:\n  beems: 3\n");
  EXPECT_NE(error_of("laser:\n  beams: 1\n").find("laser.beams"), std::string::npos);
  EXPECT_NE(error_of("preset: zerg\n").find("unknown robot preset"), std::string::npos);
  EXPECT_NE(error_of("noise_level: awful\n").find("noise_level"), std::string::npos);
  EXPECT_NE(error_of("drive:\n  max_speed_m_s: fast\n").find("drive.max_speed_m_s"),
            std::string::npos);
  EXPECT_THROW(parse_robot_config("uhf:\n  model:\n    rounds: 0\n", "r.yaml"), ConfigError);
  EXPECT_NE(error_of("slip:\n  wheel_spread: -1\n").find("slip.wheel_spread"), std::string::npos);
  EXPECT_NE(error_of("slip:\n  spin_up: x\n").find("robot.yaml:2"), std::string::npos);
}

TEST(Waypoints, ParsesPairsAndRejectsJunk) {
  const std::vector<Vec2> w = parse_waypoints("# path\n1 2\n\n3.5 -4\n", "path.txt");
  ASSERT_EQ(w.size(), 2U);
  EXPECT_EQ(w[1], Vec2(3.5, -4.0));
  try {
    parse_waypoints("1 2\n3 x\n", "path.txt");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("path.txt:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_waypoints("1 2 3\n", "p"), IoError);
  EXPECT_THROW(parse_waypoints("# nothing\n", "p"), IoError);
}

}  // namespace
}  // namespace rfidslam::io

namespace rfidslam::io {
namespace {

std::string file_bytes(const std::filesystem::path& p) { return read_text_file(p); }

TEST(SimulatedRunFolder, SameSeedGivesIdenticalFiles) {
  world::FloorPlanConfig plan;
  plan.free_area_m2 = 80.0;
  plan.seed = 3;
  const world::World w = world::generate_floor_plan(plan);
  sim::ScenarioConfig scenario;
  scenario.tour.length_m = 8.0;
  sim::RobotConfig robot = sim::robot_preset("default");
  const std::filesystem::path base =
      std::filesystem::temp_directory_path() / ("rfidslam_sim_det_" + std::to_string(::getpid()));
  std::filesystem::remove_all(base);
  std::filesystem::create_directories(base);
  auto write = [&](const std::string& name, std::uint64_t seed) {
    scenario.seed = seed;
    std::vector<rfidslam::Run> runs = sim::simulate_scenario(w, robot, scenario);
    write_run(base / name, runs.front());
    return base / name;
  };
  const auto a = write("a", 5);
  const auto b = write("b", 5);
  const auto c = write("c", 6);
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(a)) {
    const auto name = entry.path().filename();
    EXPECT_EQ(file_bytes(entry.path()), file_bytes(b / name)) << name;
    ++files;
  }
  EXPECT_GE(files, 6U);
  EXPECT_NE(file_bytes(a / "wheel_ticks.jsonl"), file_bytes(c / "wheel_ticks.jsonl"));
  std::filesystem::remove_all(base);
}

}  // namespace
}  // namespace rfidslam::io

namespace rfidslam::io {
namespace {

TEST(RobotConfigYaml, ExampleConfigsLoad) {
  const std::filesystem::path dir = std::filesystem::path(RFIDSLAM_SOURCE_DIR) / "config";
  int loaded = 0;
  for (const char* name : {"robot_default.yaml", "robot_kleiner.yaml", "robot_vorst.yaml"}) {
    EXPECT_NO_THROW(load_robot_config(dir / name)) << name;
    ++loaded;
  }
  EXPECT_EQ(load_robot_config(dir / "robot_default.yaml").uhf.model.rounds,
            sim::robot_preset("default").uhf.model.rounds);
  EXPECT_FALSE(load_robot_config(dir / "robot_vorst.yaml").hf.enabled);
  EXPECT_EQ(loaded, 3);
}

}  // namespace
}  // namespace rfidslam::io
