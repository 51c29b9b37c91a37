// An initial estimate for pose graphs whose odometry drifted by many turns (cf. LAGO, Carlone et
// al. 2014), where the optimiser started from odometry does not recover:
//
//   graph::initialize_orientation_first(graph);   // then graph::optimize(graph)
//
// (1) poses composed along the minimum-uncertainty spanning tree (Dijkstra on each edge's
// translational variance, from the fixed vertices, or the first vertex when none is fixed), so a
// place revisited after kilometres is reached through its loop edges, not through the kilometres;
// (2) orientations alone by linear least squares, each edge's 2 pi multiple taken from the tree;
// (3) positions with those orientations held, linearly (solve_linear_positions). Pose vertices
// the tree does not reach keep their pose.
#pragma once

#include "rfidslam/graph/pose_graph.hpp"

namespace rfidslam::graph {

void initialize_orientation_first(PoseGraph& graph);

}  // namespace rfidslam::graph
