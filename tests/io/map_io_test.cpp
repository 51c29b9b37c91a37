// ROS map_server maps: YAML fields, PGM and PNG decoding, map_server's pixel rule, the row
// flip, round trips, every shared map against its README, and bad input.
#include "rfidslam/io/map_io.hpp"

#include <cairo.h>
#include <gtest/gtest.h>

#include <random>

#include "io_test_util.hpp"
#include "test_support.hpp"

namespace rfidslam::io {
namespace {

std::string pgm_p5(int w, int h, int maxval, const std::vector<int>& values) {
  std::string s = "P5\n# a comment\n" + std::to_string(w) + " " + std::to_string(h) + "\n" +
                  std::to_string(maxval) + "\n";
  for (const int v : values) {
    if (maxval > 255) s += static_cast<char>(v >> 8);
    s += static_cast<char>(v & 0xff);
  }
  return s;
}

TEST(MapIo, ParsesYamlWithDefaults) {
  const MapMetadata m = parse_map_yaml("image: a.pgm\nresolution: 0.1\norigin: [-1, 2, 0.5]\n");
  EXPECT_EQ(m.image, "a.pgm");
  EXPECT_EQ(m.resolution_m, 0.1);
  EXPECT_POSE_NEAR(m.origin, Pose2(-1, 2, 0.5), 0);
  EXPECT_FALSE(m.negate);
  EXPECT_EQ(m.mode, MapMode::kTrinary);
  EXPECT_EQ(m.free_thresh, 0.196);
  const MapMetadata n = parse_map_yaml(
      "image: b.png\nresolution: 1\norigin: [0, 0, 0]\nnegate: true\nmode: scale\n"
      "occupied_thresh: 0.9\nfree_thresh: 0.1\n");
  EXPECT_TRUE(n.negate);
  EXPECT_EQ(n.mode, MapMode::kScale);
  EXPECT_EQ(n.occupied_thresh, 0.9);
}

TEST(MapIo, RejectsBadYaml) {
  const std::string base = "image: a.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n";
  const std::pair<std::string, std::string> cases[] = {
      {base + "colour: red\n", "m.yaml:4: colour: unknown key"},
      {base + "mode: fancy\n", "m.yaml:4: mode: expected trinary, scale or raw, got 'fancy'"},
      {base + "negate: 2\n", "m.yaml:4: negate: expected 0, 1, true or false, got '2'"},
      {"image: a.pgm\norigin: [0, 0, 0]\n", "m.yaml:1: resolution: required key is missing"},
      {"image: a.pgm\nresolution: 0\norigin: [0, 0, 0]\n", "m.yaml:2: resolution: must be positive"},
      {"image: a.pgm\nresolution: 1\norigin: [0, 0]\n",
       "m.yaml:3: origin: expected a list of 3 numbers"},
      {base + "free_thresh: 0.8\n", "m.yaml:4: free_thresh: must not exceed occupied_thresh"},
      {base + "occupied_thresh: 0.1\n", "m.yaml:1: free_thresh: must not exceed occupied_thresh"},
      {base + "free_thresh: nan\n", "m.yaml:4: free_thresh: expected a number, got 'nan'"},
  };
  for (const auto& [text, message] : cases) {
    SCOPED_TRACE(text);
    try {
      parse_map_yaml(text, "m.yaml");
      ADD_FAILURE() << "no error";
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()).substr(0, message.size()), message) << e.what();
    }
  }
}

TEST(MapIo, DecodesPgmVariants) {
  const GrayImage p5 = parse_pgm(pgm_p5(3, 2, 255, {0, 1, 2, 253, 254, 255}));
  EXPECT_EQ(p5.width, 3);
  EXPECT_EQ(p5.height, 2);
  EXPECT_EQ(p5.gray, (std::vector<std::uint8_t>{0, 1, 2, 253, 254, 255}));
  const GrayImage p5_16 = parse_pgm(pgm_p5(2, 1, 65535, {0, 65535}));
  EXPECT_EQ(p5_16.gray, (std::vector<std::uint8_t>{0, 255}));
  const GrayImage p5_small = parse_pgm(pgm_p5(2, 1, 1, {0, 1}));
  EXPECT_EQ(p5_small.gray, (std::vector<std::uint8_t>{0, 255}));
  const GrayImage p2 = parse_pgm("P2 # comment\n2 2\n# more\n100\n0 50\n100 25\n");
  EXPECT_EQ(p2.gray, (std::vector<std::uint8_t>{0, 128, 255, 64}));
  EXPECT_TRUE(p2.alpha.empty());
}

TEST(MapIo, RejectsBadPgm) {
  const std::pair<std::string, std::string> cases[] = {
      {"P6\n1 1\n255\nx", "i.pgm: magic: not a PGM file"},
      {"P5\n0 1\n255\n", "i.pgm: width: must be positive"},
      {"P5\n1 1\n70000\nxx", "i.pgm: maxval: value is out of range (at most 65535)"},
      {"P5\n2 2\n255\nabc", "i.pgm: pixels: image data ends early: expected 4 bytes, got 3"},
      {"P5\n2 2\n255", "i.pgm: maxval: no data after header"},
      {"P5\nx 2\n255\n", "i.pgm: width: not a number"},
      {"P5\n2", "i.pgm: height: file ends early"},
      {"P2\n2 1\n10\n3 11\n", "i.pgm: pixel 1: value is out of range (at most 10)"},
      {"P2\n2 1\n10\n3 z\n", "i.pgm: pixel 1: not a number"},
      {"P5\n60000 60000\n255\n", "i.pgm: pixels: image data ends early"},
      {pgm_p5(1, 1, 300, {301}), "i.pgm: pixels: pixel 0 exceeds maxval"},
  };
  for (const auto& [text, message] : cases) {
    SCOPED_TRACE(text);
    expect_io_error([&] { parse_pgm(text, "i.pgm"); }, message);
  }
}

TEST(MapIo, PixelRuleFollowsMapServer) {
  MapMetadata m;  // thresholds 0.65 / 0.196
  EXPECT_EQ(occupancy_of_pixel(254, 255, m), 0);
  EXPECT_EQ(occupancy_of_pixel(205, 255, m), -1);  // occ = 0.196 is not below free_thresh
  EXPECT_EQ(occupancy_of_pixel(206, 255, m), 0);
  EXPECT_EQ(occupancy_of_pixel(89, 255, m), 100);  // occ = 0.651
  EXPECT_EQ(occupancy_of_pixel(90, 255, m), -1);   // occ = 0.647
  m.negate = true;
  EXPECT_EQ(occupancy_of_pixel(0, 255, m), 0);
  EXPECT_EQ(occupancy_of_pixel(255, 255, m), 100);
  m.negate = false;
  m.mode = MapMode::kScale;
  EXPECT_EQ(occupancy_of_pixel(128, 255, m), 1 + static_cast<int>(98.0 * ((127.0 / 255.0) - 0.196) /
                                                                 (0.65 - 0.196)));
  EXPECT_EQ(occupancy_of_pixel(128, 0, m), -1);  // transparent = unknown in scale mode
  m.mode = MapMode::kRaw;
  EXPECT_EQ(occupancy_of_pixel(37, 255, m), 37);
  EXPECT_EQ(occupancy_of_pixel(101, 255, m), -1);
}

TEST(MapIo, ImageRowZeroIsTheTopOfTheGrid) {
  GrayImage img{2, 3, {0, 0, 254, 254, 205, 205}, {}};
  MapMetadata m;
  m.resolution_m = 0.5;
  m.origin = Pose2(1, 2, 0);
  const GridMap<std::int8_t> g = occupancy_from_image(img, m);
  EXPECT_EQ(g.at({0, 2}), 100);  // top image row -> highest grid row
  EXPECT_EQ(g.at({1, 1}), 0);
  EXPECT_EQ(g.at({0, 0}), -1);
  EXPECT_EQ(g.limits().origin_m(), Vec2(1, 2));
  EXPECT_EQ(g.limits().cell_of(Vec2(1.1, 2.1)), (CellIndex{0, 0}));
}

GridMap<std::int8_t> random_grid(std::mt19937_64& rng, const std::vector<std::int8_t>& values) {
  GridMap<std::int8_t> g(MapLimits(0.05, Vec2(-3.25, 1.5), 17, 9), 0);
  std::uniform_int_distribution<std::size_t> pick(0, values.size() - 1);
  for (std::int8_t& v : g.data()) v = values[pick(rng)];
  return g;
}

TEST(MapIo, TrinaryAndRawRoundTripsAreExact) {
  const TempDir dir;
  std::mt19937_64 rng(41);
  const GridMap<std::int8_t> trinary = random_grid(rng, {-1, 0, 100});
  write_map(dir.path() / "t.yaml", trinary);
  const RosMap t = read_map(dir.path() / "t.yaml");
  EXPECT_EQ(t.grid.data(), trinary.data());
  EXPECT_EQ(t.grid.limits().origin_m(), trinary.limits().origin_m());
  EXPECT_EQ(t.grid.limits().resolution_m(), 0.05);
  std::vector<std::int8_t> all;
  for (int v = -1; v <= 100; ++v) all.push_back(static_cast<std::int8_t>(v));
  const GridMap<std::int8_t> raw = random_grid(rng, all);
  write_map(dir.path() / "r.yaml", raw, MapMode::kRaw);
  EXPECT_EQ(read_map(dir.path() / "r.yaml").grid.data(), raw.data());
  EXPECT_EQ(file_names(dir.path()),
            (std::vector<std::string>{"r.pgm", "r.yaml", "t.pgm", "t.yaml"}));
}

TEST(MapIo, TrinaryWriteUsesMapSaverThresholds) {
  GridMap<std::int8_t> g(MapLimits(1.0, Vec2::Zero(), 5, 1), 0);
  g.data() = {-1, 25, 26, 64, 65};
  EXPECT_EQ(image_from_occupancy(g, MapMode::kTrinary).gray,
            (std::vector<std::uint8_t>{205, 254, 205, 205, 0}));
}

TEST(MapIo, ReadsPngWithAlphaThroughCairo) {
  const TempDir dir;
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 3, 1);
  auto* px = reinterpret_cast<std::uint32_t*>(cairo_image_surface_get_data(s));
  px[0] = 0xff000000u;  // opaque black
  px[1] = 0xfffefefeu;  // opaque 254
  px[2] = 0x00000000u;  // transparent
  cairo_surface_mark_dirty(s);
  ASSERT_EQ(cairo_surface_write_to_png(s, (dir.path() / "m.png").c_str()), CAIRO_STATUS_SUCCESS);
  cairo_surface_destroy(s);
  write_text(dir.path() / "m.yaml", "image: m.png\nresolution: 1\norigin: [0, 0, 0]\nmode: scale\n");
  const RosMap map = read_map(dir.path() / "m.yaml");
  EXPECT_EQ(map.grid.data(), (std::vector<std::int8_t>{100, 0, 100}));  // premultiplied 0 = black
  const GrayImage img = read_image(dir.path() / "m.png");
  EXPECT_EQ(img.alpha, (std::vector<std::uint8_t>{255, 255, 0}));
}

TEST(MapIo, MissingImageIsNamed) {
  const TempDir dir;
  write_text(dir.path() / "m.yaml", "image: none.pgm\nresolution: 1\norigin: [0, 0, 0]\n");
  expect_io_error([&] { read_map(dir.path() / "m.yaml"); },
                  (dir.path() / "m.yaml").string() + ": image: image file");
  write_text(dir.path() / "n.yaml", "image: m.yaml\nresolution: 1\norigin: [0, 0, 0]\n");
  expect_io_error([&] { read_map(dir.path() / "n.yaml"); },
                  (dir.path() / "m.yaml").string() + ": image: unsupported image type '.yaml'");
}

// ---- every shared map against ../shared/datasets/maps/README.md -----------------------------

struct SharedMap {
  const char* yaml;
  int width;
  int height;
  double free_m2;
};

constexpr SharedMap kSharedMaps[] = {
    {"navtut_lse_arena/lse_arena.yaml", 80, 60, 11.1},
    {"nav2_tb3_sandbox/tb3_sandbox.yaml", 384, 384, 19.8},
    {"mdr_wrs20-arena/map.yaml", 192, 416, 21.2},
    {"houseexpo_9f3a3b49/9f3a3b4917610fcc335719b8ed600b87.yaml", 3746, 3268, 35.2},
    {"houseexpo_1dfb7bd5/1dfb7bd5d9a447175a9719096fbacea7.yaml", 3746, 3268, 38.6},
    {"mdr_brsu-c069/map.yaml", 576, 544, 109.4},
    {"aws_small_house/map.yaml", 500, 500, 157.6},
    {"stage_cave/cave.yaml", 500, 500, 250.6},
    {"stage_autolab/autolab.yaml", 809, 689, 382.7},
    {"houseexpo_15ded3a1/15ded3a168cd9513b876ab36600b5650.yaml", 3746, 3268, 261.9},
    {"houseexpo_9054307f/9054307fc512d3ee57b165ed4e7adae6.yaml", 3746, 3268, 295.9},
    {"stage_hospital_section/hospital_section.yaml", 1086, 443, 694.5},
    {"houseexpo_1eb932a2/1eb932a28c3b80449c06b59a35fbf549.yaml", 3746, 3268, 553.2},
    {"houseexpo_c4513f5d/c4513f5dfd084681ed2d0c24e85b9cf7.yaml", 3746, 3268, 621.8},
    {"houseexpo_84537130/84537130db405533cae059ab74c5292e.yaml", 3746, 3268, 815.0},
    {"navtut_willow-full/willow-full.yaml", 584, 526, 1347.2},
    {"stage_hospital/hospital.yaml", 3117, 1189, 8184.7},
};

class SharedMapFile : public ::testing::TestWithParam<SharedMap> {};

TEST_P(SharedMapFile, SizeAndFreeAreaMatchReadme) {
  const SharedMap& expected = GetParam();
  RFIDSLAM_REQUIRE_DATASET(path, std::string("maps/") + expected.yaml);
  const RosMap map = read_map(path);
  EXPECT_EQ(map.grid.width(), expected.width);
  EXPECT_EQ(map.grid.height(), expected.height);
  std::size_t free_cells = 0;
  for (const std::int8_t v : map.grid.data()) free_cells += v == 0 ? 1 : 0;
  const double cell_m2 = map.metadata.resolution_m * map.metadata.resolution_m;
  // The README rounds to 0.1 m^2.
  EXPECT_NEAR(static_cast<double>(free_cells) * cell_m2, expected.free_m2, 0.06);
}

INSTANTIATE_TEST_SUITE_P(Maps, SharedMapFile, ::testing::ValuesIn(kSharedMaps),
                         [](const auto& info) {
                           std::string name =
                               std::filesystem::path(info.param.yaml).parent_path().string();
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace rfidslam::io
