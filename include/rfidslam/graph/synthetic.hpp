// Synthetic graphs with known ground truth, for tests and benchmarks: a robot driving
// boustrophedon lanes on a grid (odometry chain plus loop closures to the previous lane), and
// a grid of tags linked by displacements (the Kleiner tag graph, orientation known).
#pragma once

#include <cstddef>
#include <random>
#include <vector>

#include "rfidslam/graph/pose_graph.hpp"

namespace rfidslam::graph {

struct GridWorldConfig {
  std::size_t poses = 1000;      ///< Pose count (lanes of about sqrt(poses) poses)
  double step_m = 1.0;           ///< Distance between consecutive poses [m]
  double sigma_xy_m = 0.05;      ///< Edge translation noise [m]
  double sigma_yaw_rad = 0.01;   ///< Edge rotation noise [rad]
  double loop_probability = 0.5; ///< Chance of a loop edge to the neighbour in the previous lane
};

struct SyntheticGraph {
  PoseGraph graph;            ///< Estimate = dead reckoning of the noisy edges
  std::vector<Pose2> truth;   ///< poses() order
  std::vector<Vec2> truth_points;  ///< points() order
};

/// Pose graph: VertexId k = pose k, edges k -> k+1 and loop edges; vertex 0 not fixed.
SyntheticGraph make_grid_world(const GridWorldConfig& config, std::mt19937_64& rng);

struct TagGridConfig {
  std::size_t tags = 1000;       ///< Tag count (rows of about sqrt(tags))
  double spacing_m = 2.0;        ///< Distance between neighbouring tags [m]
  double sigma_m = 0.05;         ///< Displacement noise per axis [m]
  double loop_probability = 0.3; ///< Chance of an edge to the tag in the previous row
};

/// XY-XY graph of tags, consecutive tags linked (as the robot passes them) plus re-detections
/// of the previous row; estimate = chained noisy displacements.
SyntheticGraph make_tag_grid(const TagGridConfig& config, std::mt19937_64& rng);

}  // namespace rfidslam::graph
