// World files: round trip, bad files, ROS maps, and every map of ../shared/datasets/maps.
#include "rfidslam/io/world_io.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/map_io.hpp"
#include "rfidslam/world/generator.hpp"
#include "rfidslam/world/placement.hpp"
#include "rfidslam/world/queries.hpp"
#include "test_support.hpp"

namespace rfidslam::world {
namespace {

namespace fs = std::filesystem;

/// A fresh folder under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    path_ = fs::temp_directory_path() /
            ("rfidslam_world_io_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

const World& small_world() {
  static const World world = [] {
    World w = generate_floor_plan({.free_area_m2 = 120.0, .seed = 5, .shelves = true});
    w.hf_tags.push_back({TagId{77}, Vec2(1.25, 2.5)});
    return w;
  }();
  return world;
}

void write_text(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

TEST(WorldFiles, RoundTripIsExact) {
  const TempDir tmp;
  const World& w = small_world();
  ASSERT_GT(w.uhf_tags.size(), 100u);
  ASSERT_GT(std::count(w.slip.data().begin(), w.slip.data().end(), 1), 0);
  io::write_world(tmp.path() / "w", w);
  EXPECT_TRUE(io::is_world_file(tmp.path() / "w"));
  EXPECT_TRUE(fs::exists(tmp.path() / "w" / "map.pgm"));
  const World r = io::read_world(tmp.path() / "w");
  EXPECT_EQ(r.name, w.name);
  EXPECT_EQ(r.materials.limits().origin_m(), w.materials.limits().origin_m());
  EXPECT_EQ(r.materials.width(), w.materials.width());
  EXPECT_EQ(r.materials.data(), w.materials.data());
  EXPECT_EQ(r.slip.data(), w.slip.data());
  ASSERT_EQ(r.uhf_tags.size(), w.uhf_tags.size());
  for (std::size_t i = 0; i < w.uhf_tags.size(); ++i) {
    EXPECT_EQ(r.uhf_tags[i].id, w.uhf_tags[i].id);
    EXPECT_EQ(r.uhf_tags[i].position, w.uhf_tags[i].position);
    EXPECT_EQ(r.uhf_tags[i].facing_rad, w.uhf_tags[i].facing_rad);
  }
  ASSERT_EQ(r.hf_tags.size(), 1u);
  EXPECT_EQ(r.hf_tags[0].id, TagId{77});
  ASSERT_EQ(r.victims.size(), w.victims.size());
  for (std::size_t i = 0; i < w.victims.size(); ++i) {
    EXPECT_EQ(r.victims[i].position, w.victims[i].position);
  }
  // The ROS map beside it marks exactly the free cells free.
  const io::RosMap ros = io::read_map(tmp.path() / "w" / "map.yaml");
  EXPECT_EQ(std::count(ros.grid.data().begin(), ros.grid.data().end(), 0),
            static_cast<long>(free_cell_count(w)));
}

/// Expects read_world to throw E whose message contains `needle`.
template <typename E>
void expect_read_error(const fs::path& dir, const std::string& needle) {
  try {
    io::read_world(dir);
    ADD_FAILURE() << "no error, expected " << needle;
  } catch (const E& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(WorldFiles, BadFilesGiveFileLineAndField) {
  const TempDir tmp;
  World w = small_world();
  w.uhf_tags.resize(3);
  const fs::path dir = tmp.path() / "w";
  io::write_world(dir, w);
  write_text(dir / "uhf_tags.csv", "id,x_m,y_m,facing_rad\n1,2,3,0\n2,abc,3,0\n");
  expect_read_error<IoError>(dir, "uhf_tags.csv:3: x_m");
  write_text(dir / "uhf_tags.csv", "id,x,y\n");
  expect_read_error<IoError>(dir, "uhf_tags.csv:1: header");
  write_text(dir / "uhf_tags.csv", "id,x_m,y_m,facing_rad\n1,2,3,0,9\n");
  expect_read_error<IoError>(dir, "uhf_tags.csv:2");
  io::write_world(dir, w);
  write_text(dir / "slip_zones.csv", "x_min_m,y_min_m,x_max_m,y_max_m\n1,1,0,2\n");
  expect_read_error<IoError>(dir, "slip_zones.csv:2");
  io::write_world(dir, w);
  std::ofstream(dir / "world.yaml", std::ios::app) << "colour: blue\n";
  expect_read_error<ConfigError>(dir, "colour");
  io::write_world(dir, w);
  GridMap<std::int8_t> codes(w.materials.limits(), 9);
  io::write_map(dir / "materials.yaml", codes, io::MapMode::kRaw);
  expect_read_error<IoError>(dir, "material code");
  EXPECT_THROW(io::read_world(tmp.path() / "absent"), IoError);
}

TEST(WorldFiles, LoadsRosMapAsWorld) {
  const TempDir tmp;
  GridMap<std::int8_t> grid(MapLimits(0.1, Vec2(-2.0, -1.0), 40, 30), 100);
  for (int y = 5; y < 25; ++y) {
    for (int x = 5; x < 35; ++x) grid.at({x, y}) = 0;
  }
  fs::create_directories(tmp.path() / "lab");
  io::write_map(tmp.path() / "lab" / "map.yaml", grid);
  const World w = io::load_world(tmp.path() / "lab" / "map.yaml");
  EXPECT_EQ(w.name, "lab");
  EXPECT_DOUBLE_EQ(w.materials.limits().resolution_m(), 0.05);
  EXPECT_NEAR(free_area_m2(w), 3.0 * 2.0, 1e-9);
  EXPECT_EQ(w.materials.limits().origin_m(), Vec2(-2.0, -1.0));
}

struct MapCase {
  const char* folder;
  double largest_m2;  ///< README "largest comp." column (free area for HouseExpo)
  FreeRegion keep;
};

class DatasetMap : public ::testing::TestWithParam<MapCase> {};

TEST_P(DatasetMap, LoadsWithReadmeFreeArea) {
  const MapCase c = GetParam();
  RFIDSLAM_REQUIRE_DATASET(dir, fs::path("maps") / c.folder);
  fs::path yaml;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".yaml") yaml = entry.path();
  }
  ASSERT_FALSE(yaml.empty()) << dir;
  const World w = io::load_world(yaml, {.keep = c.keep});
  const double area = free_area_m2(w);
  // Resampling to 0.05 m thickens walls by up to one cell: within 6 % (+1 m^2 for tiny maps).
  EXPECT_NEAR(area, c.largest_m2, 0.06 * c.largest_m2 + 1.0) << c.folder;
  EXPECT_DOUBLE_EQ(w.materials.limits().resolution_m(), 0.05);
}

INSTANTIATE_TEST_SUITE_P(
    Shared, DatasetMap,
    ::testing::Values(MapCase{"navtut_lse_arena", 11.1, FreeRegion::kLargestComponent},
                      MapCase{"nav2_tb3_sandbox", 19.7, FreeRegion::kLargestComponent},
                      MapCase{"mdr_wrs20-arena", 21.1, FreeRegion::kLargestComponent},
                      MapCase{"houseexpo_9f3a3b49", 35.2, FreeRegion::kLargestComponent},
                      MapCase{"houseexpo_1dfb7bd5", 38.6, FreeRegion::kLargestComponent},
                      MapCase{"mdr_brsu-c069", 107.4, FreeRegion::kLargestComponent},
                      MapCase{"aws_small_house", 155.8, FreeRegion::kLargestComponent},
                      MapCase{"stage_cave", 195.5, FreeRegion::kLargestComponent},
                      MapCase{"stage_autolab", 239.8, FreeRegion::kLargestComponent},
                      MapCase{"houseexpo_15ded3a1", 261.9, FreeRegion::kLargestComponent},
                      MapCase{"houseexpo_9054307f", 295.9, FreeRegion::kLargestComponent},
                      MapCase{"stage_hospital_section", 500.4, FreeRegion::kLargestComponent},
                      MapCase{"houseexpo_1eb932a2", 553.2, FreeRegion::kLargestComponent},
                      MapCase{"houseexpo_c4513f5d", 621.8, FreeRegion::kLargestComponent},
                      MapCase{"houseexpo_84537130", 815.0, FreeRegion::kLargestComponent},
                      MapCase{"navtut_willow-full", 1332.6, FreeRegion::kLargestComponent},
                      MapCase{"stage_hospital", 4173.0, FreeRegion::kLargestComponent}),
    [](const ::testing::TestParamInfo<MapCase>& info) {
      std::string name = info.param.folder;
      std::replace(name.begin(), name.end(), '-', '_');
      return name;
    });

TEST(DatasetMaps, EveryFolderLoadsAndTakesPlacements) {
  RFIDSLAM_REQUIRE_DATASET(root, "maps");
  int folders = 0;
  for (const auto& entry : fs::directory_iterator(root)) {
    if (!entry.is_directory()) continue;
    ++folders;
    for (const auto& file : fs::directory_iterator(entry.path())) {
      if (file.path().extension() != ".yaml") continue;
      const fs::path size_probe = file.path();
      // Only small maps are populated here (placement cost grows with the map).
      if (entry.path().filename().string().rfind("houseexpo", 0) == 0) continue;
      if (entry.path().filename() == "stage_hospital") continue;
      World w = io::load_world(size_probe);
      populate_world(w, {}, 3);
      EXPECT_GT(w.uhf_tags.size(), 0u) << size_probe;
      EXPECT_GE(w.victims.size(), 1u) << size_probe;
    }
  }
  EXPECT_GE(folders, 17);
}

}  // namespace
}  // namespace rfidslam::world
