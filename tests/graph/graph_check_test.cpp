// Bad graphs are rejected with clear messages; components and gauge are found correctly.
#include "rfidslam/graph/graph_check.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "graph_test_util.hpp"
#include "rfidslam/graph/optimizer.hpp"

namespace rfidslam::graph {
namespace {

using testing::three_pose_line;

void expect_rejected(const PoseGraph& g, const std::string& words) {
  try {
    validate_graph(g);
    FAIL() << "expected rejection mentioning '" << words << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
  PoseGraph copy = g;
  EXPECT_THROW(optimize(copy), std::invalid_argument);
}

TEST(ValidateGraph, RejectsEmptyGraph) { expect_rejected(PoseGraph{}, "no vertices"); }

TEST(ValidateGraph, EdgeToMissingVertexIsRejectedWhenAdded) {
  PoseGraph g = three_pose_line();
  EXPECT_THROW(g.add_edge(PoseEdge{VertexId{0}, VertexId{7}, Pose2()}), std::invalid_argument);
  EXPECT_THROW(g.add_edge(PointEdge{VertexId{0}, VertexId{1}, Vec2()}), std::invalid_argument)
      << "point edge between poses: wrong kind";
}

TEST(ValidateGraph, RejectsSingularInformation) {
  PoseGraph g = three_pose_line();
  PoseEdge e{VertexId{0}, VertexId{2}, Pose2(2, 0, 0)};
  e.information(2, 2) = 0.0;
  g.add_edge(e);
  expect_rejected(g, "pose edge #3 (0 -> 2): information is not positive definite");
}

TEST(ValidateGraph, RejectsIndefiniteAndAsymmetricInformation) {
  PoseGraph g = three_pose_line();
  g.add_point({VertexId{5}, Vec2(1, 1)});
  PosePointEdge e{VertexId{1}, VertexId{5}, Vec2(0, 1)};
  e.information << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3 and -1
  PoseGraph indefinite = g;
  indefinite.add_edge(e);
  expect_rejected(indefinite, "not positive definite");
  e.information << 1.0, 0.5, 0.0, 1.0;
  g.add_edge(e);
  expect_rejected(g, "not symmetric");
}

TEST(ValidateGraph, RejectsNaN) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  PoseGraph g = three_pose_line();
  g.poses()[1].pose = Pose2(nan, 0.0, 0.0);
  expect_rejected(g, "pose 1 is not finite");
  PoseGraph h = three_pose_line();
  h.add_edge(PoseEdge{VertexId{1}, VertexId{2}, Pose2(1.0, nan, 0.0)});
  expect_rejected(h, "measurement is not finite");
  PoseGraph k = three_pose_line();
  k.add_point({VertexId{9}, Vec2(nan, 1.0)});
  expect_rejected(k, "point 9 is not finite");
}

TEST(ConnectedComponents, CountsAndLabels) {
  PoseGraph g = three_pose_line();
  g.add_point({VertexId{3}, Vec2(0, 0)});
  g.add_point({VertexId{4}, Vec2(0, 0)});
  g.add_point({VertexId{5}, Vec2(0, 0)});
  g.add_edge(PosePointEdge{VertexId{2}, VertexId{3}, Vec2()});
  g.add_edge(PointEdge{VertexId{4}, VertexId{5}, Vec2()});
  const Components c = connected_components(g);
  EXPECT_EQ(c.count, 2u);
  EXPECT_EQ(c.of_point[0], c.of_pose[0]);
  EXPECT_EQ(c.of_point[1], c.of_point[2]);
  EXPECT_NE(c.of_point[1], c.of_pose[0]);
  const Gauge gauge = choose_gauge(g);
  EXPECT_EQ(gauge.auto_fixed, VertexId{0});
  EXPECT_EQ(gauge.unanchored_components, 1u);
}

TEST(ChooseGauge, FixesFirstPointOfAPointGraph) {
  PoseGraph g;
  g.add_point({VertexId{7}, Vec2(0, 0)});
  g.add_point({VertexId{3}, Vec2(1, 0)});
  g.add_edge(PointEdge{VertexId{7}, VertexId{3}, Vec2(1, 0)});
  const Gauge gauge = choose_gauge(g);
  EXPECT_EQ(gauge.auto_fixed, VertexId{7});
  EXPECT_EQ(gauge.unanchored_components, 0u);
}

}  // namespace
}  // namespace rfidslam::graph
