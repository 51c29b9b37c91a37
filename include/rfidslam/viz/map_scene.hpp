// MapScene: what a map picture shows, in world coordinates [m]: a raster background (an
// occupancy grid or a world's materials), trajectories, graph edges and point sets (tags with
// covariance ellipses, victims, start points). Builders turn project types into layers.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rfidslam/core/grid_map.hpp"
#include "rfidslam/core/run_data.hpp"
#include "rfidslam/core/types.hpp"
#include "rfidslam/graph/pose_graph.hpp"
#include "rfidslam/viz/color.hpp"
#include "rfidslam/world/world.hpp"

namespace rfidslam::viz {

/// A legend line: a name and its colour.
struct LegendEntry {
  std::string name;
  Color color;
};

/// A raster drawn under everything else, with legend entries for the colours it uses.
struct Background {
  GridMap<Rgb8> cells;
  std::vector<LegendEntry> legend;
};

/// A path through the world: a trajectory.
struct Polyline {
  std::string name;
  std::vector<Vec2> points;
  Color color;
  double width_px = 2.0;
};

/// Independent line segments: graph edges.
struct Segments {
  std::string name;
  std::vector<std::pair<Vec2, Vec2>> segments;
  Color color;
  double width_px = 1.0;
};

enum class Marker { kCircle, kSquare, kTriangle, kDiamond, kCross };

/// One point with optional covariance (drawn as an ellipse) and label.
struct PointMark {
  Vec2 position = Vec2::Zero();
  std::optional<Cov2> cov;
  std::string label;
};

/// Points drawn with one marker: tags, victims, start points.
struct PointSet {
  std::string name;
  std::vector<PointMark> points;
  Color color;
  Marker marker = Marker::kCircle;
  double size_px = 7.0;        ///< marker diameter
  double ellipse_sigma = 2.0;  ///< covariance ellipses are drawn at this many sigma
};

/// A picture of a map. Draw order: background, edges, trajectories, points.
struct MapScene {
  std::string title;
  std::optional<Background> background;
  std::vector<Segments> edges;
  std::vector<Polyline> trajectories;
  std::vector<PointSet> points;
};

/// ROS map_server semantics: -1 unknown (grey 205), 0 free (white) .. 100 occupied (black).
Background occupancy_background(const GridMap<std::int8_t>& occupancy);

/// A world's materials, with loose ground (slip zones) tinted on free cells.
Background world_background(const world::World& world);

/// The positions of a trajectory as a named polyline.
Polyline trajectory_polyline(const std::string& name,
                             const std::vector<StampedPose>& poses,
                             const Color& color);

/// Adds the world: its materials as background, UHF and HF tags and victims as points.
void add_world(MapScene& scene, const world::World& world);

/// Adds start points of robots (triangles).
void add_start_points(MapScene& scene, const std::vector<Pose2>& starts);

/// Options for drawing a pose graph.
struct GraphStyle {
  std::string prefix = "graph";     ///< layer names start with it
  bool poses_as_trajectory = true;  ///< also draw the pose vertices in id order as a path
  std::vector<std::pair<VertexId, Cov2>> point_covariances;  ///< ellipses for these points
};

/// Adds a pose graph: pose edges between consecutive ids ("odometry"), other pose edges
/// ("loop closures"), pose-point and point-point edges ("tag edges") and point vertices.
void add_graph(MapScene& scene, const graph::PoseGraph& graph, const GraphStyle& style = {});

}  // namespace rfidslam::viz
