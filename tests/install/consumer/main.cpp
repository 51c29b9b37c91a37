// Uses the installed headers and libraries: composes two poses and builds a tiny graph.
#include <cstdio>

#include "rfidslam/core/pose2.hpp"
#include "rfidslam/core/version.hpp"
#include "rfidslam/graph/pose_graph.hpp"

int main() {
  const rfidslam::Pose2 a(1.0, 0.0, 0.5);
  const rfidslam::Pose2 b = a * a.inverse();
  rfidslam::graph::PoseGraph graph;
  graph.add_pose({rfidslam::VertexId{0}, a, true});
  graph.add_pose({rfidslam::VertexId{1}, b, false});
  graph.add_edge(rfidslam::graph::PoseEdge{rfidslam::VertexId{0}, rfidslam::VertexId{1}, a, {}});
  std::printf("rfidslam %s: %zu vertices, |a a^-1| = %.1f\n", rfidslam::version(),
              graph.vertex_count(), b.translation().norm());
  return graph.vertex_count() == 2 ? 0 : 1;
}
