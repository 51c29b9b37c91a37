// Graph formats: round trips, the shared benchmark files and their counts, and bad input.
#include "rfidslam/io/graph_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "io_test_util.hpp"
#include "rfidslam/core/errors.hpp"
#include "test_support.hpp"

namespace rfidslam::io {
namespace {

using graph::PoseGraph;

Info3 random_information(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Mat3 a;
  for (int i = 0; i < 9; ++i) a(i) = u(rng);
  const Mat3 m = a * a.transpose() + 0.1 * Mat3::Identity();
  return 0.5 * (m + m.transpose());  // exactly symmetric, as files store one triangle
}

Info2 random_information2(std::mt19937_64& rng) {
  return random_information(rng).topLeftCorner<2, 2>();
}

/// A random graph with every kind of vertex and edge and a few fixed vertices.
PoseGraph random_graph(std::mt19937_64& rng, bool with_points) {
  PoseGraph g;
  const int n = 12;
  for (int i = 0; i < n; ++i) g.add_pose({VertexId{i}, testing::random_pose(rng), i == 0});
  for (int i = 0; i + 1 < n; ++i) {
    g.add_edge(graph::PoseEdge{VertexId{i}, VertexId{i + 1}, testing::random_pose(rng, 1.0),
                               random_information(rng)});
  }
  g.add_edge(graph::PoseEdge{VertexId{n - 1}, VertexId{0}, testing::random_pose(rng),
                             random_information(rng)});
  if (!with_points) return g;
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int k = 0; k < 4; ++k) {
    g.add_point({VertexId{100 + k}, Vec2(u(rng), u(rng)), k == 3});
    g.add_edge(graph::PosePointEdge{VertexId{k}, VertexId{100 + k}, Vec2(u(rng), u(rng)),
                                    random_information2(rng)});
  }
  g.add_edge(graph::PointEdge{VertexId{100}, VertexId{101}, Vec2(u(rng), u(rng)),
                              random_information2(rng)});
  return g;
}

void expect_same_graph(const PoseGraph& a, const PoseGraph& b) {
  ASSERT_EQ(a.poses().size(), b.poses().size());
  ASSERT_EQ(a.points().size(), b.points().size());
  ASSERT_EQ(a.pose_edges().size(), b.pose_edges().size());
  ASSERT_EQ(a.pose_point_edges().size(), b.pose_point_edges().size());
  ASSERT_EQ(a.point_edges().size(), b.point_edges().size());
  for (std::size_t i = 0; i < a.poses().size(); ++i) {
    EXPECT_EQ(a.poses()[i].id, b.poses()[i].id);
    EXPECT_EQ(a.poses()[i].fixed, b.poses()[i].fixed);
    EXPECT_POSE_NEAR(a.poses()[i].pose, b.poses()[i].pose, 1e-15);
  }
  for (std::size_t i = 0; i < a.points().size(); ++i) {
    EXPECT_EQ(a.points()[i].id, b.points()[i].id);
    EXPECT_EQ(a.points()[i].fixed, b.points()[i].fixed);
    EXPECT_EQ(a.points()[i].position, b.points()[i].position);
  }
  for (std::size_t i = 0; i < a.pose_edges().size(); ++i) {
    EXPECT_EQ(a.pose_edges()[i].from, b.pose_edges()[i].from);
    EXPECT_EQ(a.pose_edges()[i].to, b.pose_edges()[i].to);
    EXPECT_POSE_NEAR(a.pose_edges()[i].measurement, b.pose_edges()[i].measurement, 1e-15);
    EXPECT_EQ(a.pose_edges()[i].information, b.pose_edges()[i].information);
  }
  for (std::size_t i = 0; i < a.pose_point_edges().size(); ++i) {
    EXPECT_EQ(a.pose_point_edges()[i].measurement, b.pose_point_edges()[i].measurement);
    EXPECT_EQ(a.pose_point_edges()[i].information, b.pose_point_edges()[i].information);
  }
  for (std::size_t i = 0; i < a.point_edges().size(); ++i) {
    EXPECT_EQ(a.point_edges()[i].measurement, b.point_edges()[i].measurement);
    EXPECT_EQ(a.point_edges()[i].information, b.point_edges()[i].information);
  }
}

TEST(GraphIo, G2oRoundTripIsExact) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const PoseGraph g = random_graph(rng, true);
    const std::string text = format_graph(g, GraphFormat::kG2o);
    const PoseGraph back = parse_graph(text, GraphFormat::kG2o);
    expect_same_graph(g, back);
    EXPECT_EQ(format_graph(back, GraphFormat::kG2o), text);
  }
}

TEST(GraphIo, ToroRoundTripIsExact) {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    PoseGraph g = random_graph(rng, false);
    g.set_fixed(VertexId{0}, false);  // TORO has no FIX record
    const std::string text = format_graph(g, GraphFormat::kToro);
    expect_same_graph(g, parse_graph(text, GraphFormat::kToro));
  }
}

TEST(GraphIo, ToroInformationOrderDiffersFromG2o) {
  // I11 I12 I22 I33 I13 I23 in TORO; I11 I12 I13 I22 I23 I33 in g2o.
  const PoseGraph toro = parse_graph(
      "VERTEX2 0 0 0 0\nVERTEX2 1 1 0 0\nEDGE2 0 1 1 0 0 10 1 20 30 2 3\n", GraphFormat::kToro);
  const PoseGraph g2o = parse_graph(
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 10 1 2 20 3 30\n",
      GraphFormat::kG2o);
  Info3 expected;
  expected << 10, 1, 2, 1, 20, 3, 2, 3, 30;
  EXPECT_EQ(toro.pose_edges()[0].information, expected);
  EXPECT_EQ(g2o.pose_edges()[0].information, expected);
}

TEST(GraphIo, ToroRefusesPoints) {
  std::mt19937_64 rng(13);
  EXPECT_THROW(format_graph(random_graph(rng, true), GraphFormat::kToro), IoError);
}

TEST(GraphIo, GtsamCovarianceBecomesInformationAndPosesAreComposed) {
  const PoseGraph g = parse_graph(
      "ODOMETRY 0 1 1 0 1.5707963267948966 0.01 0 0 0.04 0 0.25\n"
      "ODOMETRY 1 3 2 0 0 0.01 0 0 0.01 0 0.01\n"
      "LANDMARK 1 2 1 0 0.5 0 0.5\n"
      "LANDMARK 3 2 9 9 0.5 0 0.5\n",
      GraphFormat::kGtsam);
  ASSERT_EQ(g.poses().size(), 3u);
  ASSERT_EQ(g.points().size(), 1u);
  EXPECT_MATRIX_NEAR(g.pose_edges()[0].information.diagonal(), Vec3(100, 25, 4), 1e-9);
  EXPECT_POSE_NEAR(g.pose(VertexId{1}).pose, Pose2(1, 0, kPi / 2), 1e-12);
  EXPECT_POSE_NEAR(g.pose(VertexId{3}).pose, Pose2(1, 2, kPi / 2), 1e-12);
  // The landmark sits where its first observation (from pose 1) puts it.
  EXPECT_MATRIX_NEAR(g.point(VertexId{2}).position, Vec2(1, 1), 1e-12);
  EXPECT_MATRIX_NEAR(g.pose_point_edges()[0].information, Info2(Info2::Identity() * 2.0), 1e-12);
}

TEST(GraphIo, GtsamCannotBeWritten) {
  EXPECT_THROW(format_graph(PoseGraph{}, GraphFormat::kGtsam), IoError);
}

TEST(GraphIo, EdgesOnlyFileComposesOdometry) {
  const PoseGraph g = parse_graph(
      "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n"
      "EDGE_SE2 2 1 1 0 3.141592653589793 1 0 0 1 0 1\n"  // reversed: 1 -> 2 is its inverse
      "EDGE_SE2 0 2 5 5 0 1 0 0 1 0 1\n",
      GraphFormat::kG2o);
  ASSERT_EQ(g.poses().size(), 3u);
  EXPECT_POSE_NEAR(g.pose(VertexId{0}).pose, Pose2(), 0);
  EXPECT_POSE_NEAR(g.pose(VertexId{2}).pose, Pose2(2, 0, kPi), 1e-12);
}

TEST(GraphIo, EdgesOnlyFileWithGapIsAnError) {
  expect_io_error([] { parse_graph("EDGE_SE2 0 2 1 0 0 1 0 0 1 0 1\nEDGE_SE2 2 3 1 0 0 1 0 0 1 0 1\n"
                                   "EDGE_SE2 5 6 1 0 0 1 0 0 1 0 1\n",
                                   GraphFormat::kG2o, "x.g2o"); },
                  "x.g2o: vertices: file has no vertices, and no edge joins consecutive poses 3 "
                  "and 5");
}

TEST(GraphIo, FixAndCommentsAndCrlf) {
  const PoseGraph g = parse_graph(
      "# a comment\r\nVERTEX_SE2 0 0 0 0\r\n\r\nVERTEX_XY 1 2 3\r\nFIX 0 1\r\n", GraphFormat::kG2o);
  EXPECT_TRUE(g.poses()[0].fixed);
  EXPECT_TRUE(g.points()[0].fixed);
}

TEST(GraphIo, DetectsFormatByExtensionThenFirstRecord) {
  const TempDir dir;
  EXPECT_EQ(detect_graph_format(dir.path() / "a.g2o"), GraphFormat::kG2o);
  EXPECT_EQ(detect_graph_format(dir.path() / "a.graph"), GraphFormat::kToro);
  EXPECT_EQ(detect_graph_format(dir.path() / "a.txt"), GraphFormat::kGtsam);
  write_text(dir.path() / "toro.dat", "# c\nVERTEX2 0 0 0 0\n");
  EXPECT_EQ(detect_graph_format(dir.path() / "toro.dat"), GraphFormat::kToro);
  write_text(dir.path() / "odd.dat", "HELLO\n");
  EXPECT_THROW(detect_graph_format(dir.path() / "odd.dat"), IoError);
}

TEST(GraphIo, WriteIsAtomicAndLeavesNoTemporaryFile) {
  const TempDir dir;
  std::mt19937_64 rng(14);
  const PoseGraph g = random_graph(rng, true);
  write_graph(dir.path() / "g.g2o", g);
  EXPECT_THROW(write_graph(dir.path() / "g.graph", g, GraphFormat::kToro), IoError);
  EXPECT_THROW(write_graph(dir.path() / "missing" / "g.g2o", g), IoError);
  EXPECT_EQ(file_names(dir.path()), std::vector<std::string>{"g.g2o"});
  expect_same_graph(g, read_graph(dir.path() / "g.g2o"));
}

// ---- bad input: file:line: field: what --------------------------------------------------

struct BadCase {
  const char* text;
  const char* message;
};

TEST(GraphIo, RejectsBadG2oWithFileLineAndField) {
  const BadCase cases[] = {
      {"VERTEX_SE2 0 0 0\n", "g.g2o:1: yaw: missing value (line ends early)"},
      {"VERTEX_SE2 0 0 abc 0\n", "g.g2o:1: y: 'abc' is not a number"},
      {"VERTEX_SE2 0 0 1.5x 0\n", "g.g2o:1: y: '1.5x' is not a number"},
      {"VERTEX_SE2 0 nan 0 0\n", "g.g2o:1: x: 'nan' is not finite"},
      {"VERTEX_SE2 0 0 0 -inf\n", "g.g2o:1: yaw: '-inf' is not finite"},
      {"VERTEX_SE2 0.5 0 0 0\n", "g.g2o:1: id: '0.5' is not an integer"},
      {"VERTEX_SE2 0 0 0 0 7\n", "g.g2o:1: unexpected extra value '7'"},
      {"VERTEX_SE2 0 0 0 0\nVERTEX_XY 0 1 1\n", "g.g2o:2: id: duplicate vertex id 0"},
      {"VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n", "g.g2o:2: to: unknown vertex id 1"},
      {"VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 -1 0 1\n",
       "g.g2o:3: information: matrix is not positive definite"},
      {"VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0 0 0\nEDGE_SE2 0 1 1 0 0 1 2 0 1 0 1\n",
       "g.g2o:3: information: matrix is not positive definite"},
      {"VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0\n",
       "g.g2o:3: information: missing value (line ends early)"},
      {"VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 0 1 0 0 1 0 0 1 0 1\n",
       "g.g2o:2: to: edge joins vertex 0 to itself"},
      {"VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0 0 0\nEDGE_SE2_XY 0 1 1 0 1 0 1\n",
       "g.g2o:3: point: vertex 1 is a pose, expected a point"},
      {"VERTEX_XY 0 0 0\nVERTEX_SE2 1 0 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n",
       "g.g2o:3: from: vertex 0 is a point, expected a pose"},
      {"VERTEX_SE2 0 0 0 0\nFIX 3\n", "g.g2o:2: id: FIX names unknown vertex 3"},
      {"VERTEX_SE2 0 0 0 0\nFIX\n", "g.g2o:2: id: missing value (line ends early)"},
      {"PARAMS_SE2OFFSET 0 0 0 0\n",
       "g.g2o:1: record: unsupported g2o record type 'PARAMS_SE2OFFSET'"},
      {"VERTEX_SE2 99999999999999999999 0 0 0\n",
       "g.g2o:1: id: '99999999999999999999' is not an integer"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.text);
    expect_io_error([&] { parse_graph(c.text, GraphFormat::kG2o, "g.g2o"); }, c.message);
  }
}

TEST(GraphIo, RejectsBadToroAndGtsam) {
  expect_io_error([] { parse_graph("VERTEX2 0 0 0 0\nVERTEX3 1 0 0 0 0 0 0\n", GraphFormat::kToro,
                                   "t.graph"); },
                  "t.graph:2: record: unsupported TORO record type 'VERTEX3'");
  expect_io_error([] { parse_graph("VERTEX2 0 0 0 0\nVERTEX2 1 0 0 0\n"
                                   "EDGE2 0 1 1 0 0 1 0 1 1 5 0\n", GraphFormat::kToro, "t.graph"); },
                  "t.graph:3: information: matrix is not positive definite");
  expect_io_error([] { parse_graph("ODOMETRY 0 1 1 0 0 1 0 0 1 0 0\n", GraphFormat::kGtsam,
                                   "v.txt"); },
                  "v.txt:1: covariance: matrix is not positive definite");
  expect_io_error([] { parse_graph("ODOMETRY 0 1 1 0 0 1 0 0 1 0 1\nLANDMARK 7 2 1 1 1 0 1\n",
                                   GraphFormat::kGtsam, "v.txt"); },
                  "v.txt:2: pose: unknown vertex id 7");
  expect_io_error([] { parse_graph("ODOMETRY 0 1 1 0 0 1 0 0 1 0 1\nLANDMARK 0 1 1 1 1 0 1\n",
                                   GraphFormat::kGtsam, "v.txt"); },
                  "v.txt:2: id: duplicate vertex id 1");
  EXPECT_NO_THROW(parse_graph("ODOMETRY 0 1 1 0 0 1 0 0 1 0 1 \t", GraphFormat::kGtsam));
}

// ---- the shared benchmark files ------------------------------------------------------------

struct GraphFile {
  const char* path;
  std::size_t poses;
  std::size_t points;
  std::size_t pose_edges;
  std::size_t pose_point_edges;
};

// Counts from ../shared/datasets/posegraph/README.md.
constexpr GraphFile kGraphFiles[] = {
    {"posegraph/sesync_intel.g2o", 1728, 0, 2512, 0},
    {"posegraph/sesync_manhattan.g2o", 3500, 0, 5453, 0},
    {"posegraph/sesync_city10000.g2o", 10000, 0, 20687, 0},
    {"posegraph/sesync_CSAIL.g2o", 1045, 0, 1172, 0},
    {"posegraph/sesync_ais2klinik.g2o", 15115, 0, 16727, 0},
    {"posegraph/carlone_input_M3500_g2o.g2o", 3500, 0, 5453, 0},
    {"posegraph/carlone_input_INTEL_g2o.g2o", 1228, 0, 1483, 0},
    {"posegraph/carlone_CSAIL_P_toro.graph", 1045, 0, 1172, 0},
    {"posegraph/carlone_FR079_P_toro.graph", 989, 0, 1217, 0},
    {"posegraph/gtsam_victoria_park.txt", 6969, 151, 6968, 3640},
    {"posegraph/derived/sesync_manhattan_odominit.g2o", 3500, 0, 5453, 0},
    {"posegraph/derived/sesync_CSAIL_odominit.g2o", 1045, 0, 1172, 0},
    {"posegraph/derived/carlone_CSAIL_P_toro.g2o", 1045, 0, 1172, 0},
    {"posegraph/derived/carlone_FR079_P_toro.g2o", 989, 0, 1217, 0},
};

class SharedGraphFile : public ::testing::TestWithParam<GraphFile> {};

TEST_P(SharedGraphFile, CountsMatchReadme) {
  const GraphFile& f = GetParam();
  RFIDSLAM_REQUIRE_DATASET(path, f.path);
  const PoseGraph g = read_graph(path);
  EXPECT_EQ(g.poses().size(), f.poses);
  EXPECT_EQ(g.points().size(), f.points);
  EXPECT_EQ(g.pose_edges().size(), f.pose_edges);
  EXPECT_EQ(g.pose_point_edges().size(), f.pose_point_edges);
  EXPECT_TRUE(g.point_edges().empty());
}

INSTANTIATE_TEST_SUITE_P(Posegraph, SharedGraphFile, ::testing::ValuesIn(kGraphFiles),
                         [](const auto& info) {
                           std::string name = std::filesystem::path(info.param.path).stem();
                           if (std::string(info.param.path).find("derived") != std::string::npos) {
                             name = "derived_" + name;
                           }
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

TEST(GraphIo, OdometryInitMatchesDerivedFiles) {
  RFIDSLAM_REQUIRE_DATASET(edges_only, "posegraph/sesync_manhattan.g2o");
  RFIDSLAM_REQUIRE_DATASET(derived, "posegraph/derived/sesync_manhattan_odominit.g2o");
  const PoseGraph ours = read_graph(edges_only);
  const PoseGraph theirs = read_graph(derived);
  ASSERT_EQ(ours.poses().size(), theirs.poses().size());
  for (const graph::PoseVertex& v : theirs.poses()) {
    // The derived file prints 9 significant digits; the chain drifts to a few hundred metres.
    EXPECT_POSE_NEAR(ours.pose(v.id).pose, v.pose, 1e-5);
  }
}

TEST(GraphIo, SharedToroEqualsItsG2oConversion) {
  RFIDSLAM_REQUIRE_DATASET(toro, "posegraph/carlone_FR079_P_toro.graph");
  RFIDSLAM_REQUIRE_DATASET(g2o, "posegraph/derived/carlone_FR079_P_toro.g2o");
  expect_same_graph(read_graph(toro), read_graph(g2o));
}

TEST(GraphIo, SharedFileRoundTripsThroughG2o) {
  RFIDSLAM_REQUIRE_DATASET(path, "posegraph/gtsam_victoria_park.txt");
  const PoseGraph g = read_graph(path);
  expect_same_graph(g, parse_graph(format_graph(g, GraphFormat::kG2o), GraphFormat::kG2o));
}

}  // namespace
}  // namespace rfidslam::io
