#include "rfidslam/viz/map_scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace rfidslam::viz {
namespace {

bool has_legend(const Background& bg, const std::string& name) {
  return std::any_of(bg.legend.begin(), bg.legend.end(),
                     [&](const LegendEntry& e) { return e.name == name; });
}

TEST(OccupancyBackground, FollowsMapServerShades) {
  GridMap<std::int8_t> grid(MapLimits(0.5, Vec2::Zero(), 4, 1), 0);
  grid.at({1, 0}) = 100;
  grid.at({2, 0}) = -1;
  grid.at({3, 0}) = 50;
  const Background bg = occupancy_background(grid);
  EXPECT_EQ(bg.cells.at({0, 0}), (Rgb8{255, 255, 255}));
  EXPECT_EQ(bg.cells.at({1, 0}), (Rgb8{0, 0, 0}));
  EXPECT_EQ(bg.cells.at({2, 0}), (Rgb8{205, 205, 205}));
  EXPECT_EQ(bg.cells.at({3, 0}).r, 127);
  EXPECT_TRUE(has_legend(bg, "unknown"));
}

TEST(WorldBackground, ColoursMaterialsAndSlip) {
  world::World w;
  const MapLimits limits(0.1, Vec2::Zero(), 4, 1);
  w.materials = GridMap<world::Material>(limits, world::Material::kFree);
  w.materials.at({1, 0}) = world::Material::kGlass;
  w.materials.at({2, 0}) = world::Material::kObstacle;
  w.slip = GridMap<std::uint8_t>(limits, 0);
  w.slip.at({3, 0}) = 1;
  const Background bg = world_background(w);
  EXPECT_EQ(bg.cells.at({0, 0}), (Rgb8{255, 255, 255}));
  EXPECT_NE(bg.cells.at({1, 0}), bg.cells.at({2, 0}));
  EXPECT_NE(bg.cells.at({3, 0}), bg.cells.at({0, 0}));
  EXPECT_TRUE(has_legend(bg, "glass"));
  EXPECT_TRUE(has_legend(bg, "obstacle"));
  EXPECT_TRUE(has_legend(bg, "loose ground (slip)"));
  EXPECT_FALSE(has_legend(bg, "wall"));
}

TEST(AddWorld, AddsTagsAndVictimsAsPointSets) {
  world::World w;
  w.materials =
      GridMap<world::Material>(MapLimits(0.1, Vec2::Zero(), 2, 2), world::Material::kFree);
  w.uhf_tags.push_back({TagId{1}, Vec2(0.1, 0.1), 0.0});
  w.victims.push_back({3, Vec2(0.15, 0.05)});
  MapScene scene;
  add_world(scene, w);
  ASSERT_TRUE(scene.background);
  ASSERT_EQ(scene.points.size(), 2u);  // no HF tags: no empty layer
  EXPECT_EQ(scene.points[0].name, "UHF tags");
  EXPECT_EQ(scene.points[1].points[0].label, "V3");
}

TEST(AddGraph, SplitsOdometryLoopAndTagEdges) {
  graph::PoseGraph g;
  for (int i = 0; i < 4; ++i) g.add_pose({VertexId{i}, Pose2(i, 0, 0)});
  g.add_point({VertexId{10}, Vec2(1, 1)});
  g.add_edge(graph::PoseEdge{VertexId{0}, VertexId{1}, Pose2(1, 0, 0)});
  g.add_edge(graph::PoseEdge{VertexId{1}, VertexId{2}, Pose2(1, 0, 0)});
  g.add_edge(graph::PoseEdge{VertexId{3}, VertexId{0}, Pose2(-3, 0, 0)});
  g.add_edge(graph::PosePointEdge{VertexId{2}, VertexId{10}, Vec2(-1, 1)});
  MapScene scene;
  add_graph(scene, g, {.point_covariances = {{VertexId{10}, Cov2::Identity()}}});
  ASSERT_EQ(scene.edges.size(), 3u);
  EXPECT_EQ(scene.edges[0].segments.size(), 2u);
  EXPECT_EQ(scene.edges[1].segments.size(), 1u);
  EXPECT_EQ(scene.edges[2].segments[0].second, Vec2(1, 1));
  ASSERT_EQ(scene.trajectories.size(), 1u);
  EXPECT_EQ(scene.trajectories[0].points.size(), 4u);
  ASSERT_EQ(scene.points.size(), 1u);
  EXPECT_TRUE(scene.points[0].points[0].cov.has_value());
  EXPECT_EQ(scene.points[0].points[0].label, "10");
}

TEST(TrajectoryPolyline, KeepsPositionsInOrder) {
  const Polyline line =
      trajectory_polyline("odometry", {{0.0, {1, 2, 0}}, {1.0, {3, 4, 1}}}, palette_color(1));
  ASSERT_EQ(line.points.size(), 2u);
  EXPECT_EQ(line.points[1], Vec2(3, 4));
  EXPECT_EQ(to_hex(line.color), "#ff7f0e");
}

}  // namespace
}  // namespace rfidslam::viz
