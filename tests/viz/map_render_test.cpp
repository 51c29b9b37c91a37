#include "rfidslam/viz/map_render.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "rfidslam/core/errors.hpp"
#include "viz_test_support.hpp"

namespace rfidslam::viz {
namespace {

using testing::PngImage;
using testing::read_file;
using testing::TempDir;

// A 10 m x 5 m grid (0.1 m cells): free inside, occupied border.
GridMap<std::int8_t> boxed_grid() {
  GridMap<std::int8_t> grid(MapLimits(0.1, Vec2(-2.0, -1.0), 100, 50), 0);
  for (int x = 0; x < 100; ++x) grid.at({x, 0}) = grid.at({x, 49}) = 100;
  for (int y = 0; y < 50; ++y) grid.at({0, y}) = grid.at({99, y}) = 100;
  return grid;
}

MapScene scene_with_trajectory() {
  MapScene scene;
  scene.background = occupancy_background(boxed_grid());
  scene.trajectories.push_back({"truth", {{-1.0, 1.5}, {6.0, 1.5}}, rgb(214, 39, 40), 3.0});
  return scene;
}

TEST(LayoutMap, FitsTheRequestedWidth) {
  const MapLayout layout =
      layout_map(scene_with_trajectory(), {.max_width_px = 540, .margin_px = 20});
  EXPECT_EQ(layout.width_px, 540);
  EXPECT_DOUBLE_EQ(layout.px_per_m, 50.0);  // 500 px for 10 m
  EXPECT_EQ(layout.map_height_px, 250);
  EXPECT_GT(layout.footer_height_px, 0);
  EXPECT_EQ(layout.height_px, 20 + 250 + layout.footer_height_px + 20);
  EXPECT_NEAR(layout.to_pixel(Vec2(-2.0, 4.0)).x(), 20.0, 1e-9);
  EXPECT_NEAR(layout.to_pixel(Vec2(-2.0, 4.0)).y(), 20.0, 1e-9);
}

TEST(LayoutMap, HeightBoundShrinksTheScale) {
  const MapLayout layout =
      layout_map(scene_with_trajectory(), {.max_width_px = 1000, .max_height_px = 100});
  EXPECT_DOUBLE_EQ(layout.px_per_m, 20.0);
  EXPECT_EQ(layout.map_width_px, 200);
}

TEST(LayoutMap, EmptySceneStillHasAnArea) {
  const MapLayout layout = layout_map(MapScene{}, {.max_width_px = 200});
  EXPECT_GT(layout.px_per_m, 0.0);
  EXPECT_GT(layout.height_px, 0);
}

TEST(SceneBounds, IncludeCovarianceEllipses) {
  MapScene scene;
  scene.points.push_back({"tags",
                          {{Vec2(0, 0), Cov2(Vec2(4.0, 1.0).asDiagonal()), "1"}},
                          rgb(0, 0, 0),
                          Marker::kCircle,
                          6.0,
                          2.0});
  const Bounds b = scene_bounds(scene);
  EXPECT_NEAR(b.max.x(), 4.0, 1e-9);  // 2 sigma of sqrt(4)
  EXPECT_NEAR(b.min.y(), -4.0, 1e-9);
}

TEST(ScaleBar, IsOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(scale_bar_length_m(10.0), 2.0);
  EXPECT_DOUBLE_EQ(scale_bar_length_m(30.0), 5.0);
  EXPECT_DOUBLE_EQ(scale_bar_length_m(4.0), 0.5);
  EXPECT_DOUBLE_EQ(scale_bar_length_m(600.0), 100.0);
  for (double w = 0.3; w < 5000.0; w *= 1.37) {
    const double l = scale_bar_length_m(w);
    EXPECT_LE(l, w / 5.0 * (1 + 1e-12));
    EXPECT_GT(l, w / 5.0 / 2.5 * (1 - 1e-12));
  }
}

TEST(RenderMap, PngShowsTrajectoryAndWallsInTheirColours) {
  const TempDir dir;
  const MapScene scene = scene_with_trajectory();
  const MapRenderOptions options{.max_width_px = 540};
  render_map(scene, dir / "map.png", options);
  const PngImage image(dir / "map.png");
  const MapLayout layout = layout_map(scene, options);
  EXPECT_EQ(image.width(), layout.width_px);
  EXPECT_EQ(image.height(), layout.height_px);
  const Vec2 on_line = layout.to_pixel(Vec2(2.0, 1.5));
  EXPECT_EQ(image.at(static_cast<int>(on_line.x()), static_cast<int>(on_line.y())),
            (Rgb8{214, 39, 40}));
  const Vec2 wall = layout.to_pixel(Vec2(-1.95, 0.0));  // the left border column
  EXPECT_EQ(image.at(static_cast<int>(wall.x()), static_cast<int>(wall.y())), (Rgb8{0, 0, 0}));
  const Vec2 free = layout.to_pixel(Vec2(2.0, 0.0));
  EXPECT_EQ(image.at(static_cast<int>(free.x()), static_cast<int>(free.y())),
            (Rgb8{255, 255, 255}));
}

TEST(RenderMap, DownsamplingKeepsThinWalls) {
  // 0.01 m cells drawn at 1 px per 0.1 m: a one-cell wall must survive.
  GridMap<std::int8_t> grid(MapLimits(0.01, Vec2::Zero(), 1000, 1000), 0);
  for (int y = 0; y < 1000; ++y) grid.at({503, y}) = 100;
  MapScene scene;
  scene.background = occupancy_background(grid);
  const TempDir dir;
  render_map(scene, dir / "thin.png", {.max_width_px = 140, .margin_px = 20});
  const PngImage image(dir / "thin.png");
  const MapLayout layout = layout_map(scene, {.max_width_px = 140, .margin_px = 20});
  const Vec2 p = layout.to_pixel(Vec2(5.035, 5.0));
  EXPECT_EQ(image.at(static_cast<int>(p.x()), static_cast<int>(p.y())), (Rgb8{0, 0, 0}));
}

TEST(RenderMap, SvgIsValidAndDeterministic) {
  const TempDir dir;
  MapScene scene = scene_with_trajectory();
  scene.title = "A <map> & more";
  scene.points.push_back({"tags", {{Vec2(1, 1), Cov2::Identity() * 0.04, "7"}}, rgb(0, 150, 136)});
  render_map(scene, dir / "a.svg");
  render_map(scene, dir / "b.svg");
  const std::string a = read_file(dir / "a.svg");
  EXPECT_EQ(a.rfind("<?xml", 0), 0u);
  EXPECT_NE(a.find("<svg"), std::string::npos);
  EXPECT_NE(a.find("</svg>"), std::string::npos);
  EXPECT_EQ(a, read_file(dir / "b.svg"));
}

TEST(RenderMap, RejectsUnknownExtensionWithoutWriting) {
  const TempDir dir;
  EXPECT_THROW(render_map(scene_with_trajectory(), dir / "map.jpg"), IoError);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(RenderMap, FailsCleanlyForMissingFolder) {
  const TempDir dir;
  EXPECT_THROW(render_map(scene_with_trajectory(), dir / "missing" / "map.png"), IoError);
}

}  // namespace
}  // namespace rfidslam::viz
