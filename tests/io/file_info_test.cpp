// describe_file and friends: what `rfidslam info` prints for each kind of file.
#include "rfidslam/io/file_info.hpp"

#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "rfidslam/io/graph_io.hpp"
#include "rfidslam/io/map_io.hpp"
#include "rfidslam/io/run_io.hpp"
#include "rfidslam/io/tum_io.hpp"
#include "test_support.hpp"

namespace rfidslam::io {
namespace {

TEST(FileInfo, GraphCountsBoundsAndComponents) {
  const graph::PoseGraph g = parse_graph(
      "VERTEX_SE2 0 -1 0 0\nVERTEX_SE2 1 2 3 0\nVERTEX_XY 5 0 7\nVERTEX_SE2 9 0 0 0\nFIX 0\n"
      "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2_XY 1 5 1 1 1 0 1\n",
      GraphFormat::kG2o);
  const auto j = describe_graph(g);
  EXPECT_EQ(j["vertices"]["VERTEX_SE2"], 3);
  EXPECT_EQ(j["vertices"]["VERTEX_XY"], 1);
  EXPECT_EQ(j["edges"]["EDGE_SE2"], 1);
  EXPECT_EQ(j["edges"]["EDGE_SE2_XY"], 1);
  EXPECT_EQ(j["fixed"], 1);
  EXPECT_EQ(j["bounds_m"]["min_x"], -1.0);
  EXPECT_EQ(j["bounds_m"]["max_y"], 7.0);
  EXPECT_EQ(j["components"], 2);  // vertex 9 is alone
  EXPECT_EQ(j["connected"], false);
  EXPECT_EQ(count_components(graph::PoseGraph{}), 0u);
}

TEST(FileInfo, ComponentsMatchBruteForceFloodFill) {
  std::mt19937_64 rng(51);
  for (int trial = 0; trial < 50; ++trial) {
    graph::PoseGraph g;
    const int n = 30;
    for (int i = 0; i < n; ++i) g.add_pose({VertexId{i}, Pose2()});
    std::uniform_int_distribution<int> pick(0, n - 1);
    std::vector<std::vector<int>> adjacent(n);
    for (int k = 0; k < 20; ++k) {
      const int a = pick(rng), b = pick(rng);
      if (a == b) continue;
      g.add_edge(graph::PoseEdge{VertexId{a}, VertexId{b}, Pose2(), Info3::Identity()});
      adjacent[a].push_back(b);
      adjacent[b].push_back(a);
    }
    std::vector<bool> seen(n, false);
    std::size_t components = 0;
    for (int s = 0; s < n; ++s) {
      if (seen[s]) continue;
      ++components;
      std::vector<int> stack{s};
      seen[s] = true;
      while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        for (const int w : adjacent[v]) {
          if (!seen[w]) {
            seen[w] = true;
            stack.push_back(w);
          }
        }
      }
    }
    EXPECT_EQ(count_components(g), components);
  }
}

TEST(FileInfo, DescribesEveryKindOfFile) {
  const TempDir dir;
  write_text(dir.path() / "g.g2o", "VERTEX_SE2 0 0 0 0\n");
  EXPECT_EQ(describe_file(dir.path() / "g.g2o")["format"], "g2o");
  write_text(dir.path() / "v.txt", "ODOMETRY 0 1 1 0 0 1 0 0 1 0 1\n");
  EXPECT_EQ(describe_file(dir.path() / "v.txt")["format"], "gtsam");
  write_tum(dir.path() / "t.txt", {{1, Pose2()}, {3, Pose2(3, 4, 0)}, {4, Pose2(3, 5, 0)}});
  const auto t = describe_file(dir.path() / "t.txt");
  EXPECT_EQ(t["kind"], "trajectory");
  EXPECT_EQ(t["poses"], 3);
  EXPECT_EQ(t["length_m"], 6.0);
  EXPECT_EQ(t["span_s"], 3.0);
  GridMap<std::int8_t> grid(MapLimits(0.5, Vec2::Zero(), 4, 2), 0);
  grid.data() = {0, 0, 0, 100, -1, -1, 100, 0};
  write_map(dir.path() / "m.yaml", grid);
  const auto m = describe_file(dir.path() / "m.yaml");
  EXPECT_EQ(m["kind"], "map");
  EXPECT_EQ(m["cells"]["free"], 4);
  EXPECT_EQ(m["cells"]["occupied"], 2);
  EXPECT_EQ(m["cells"]["unknown"], 2);
  EXPECT_EQ(m["area_m2"]["free"], 1.0);
  rfidslam::Run run;
  run.imu = {{2, 0, 0}, {5.5, 0, 0}};
  write_run(dir.path() / "run", run);
  const auto r = describe_file(dir.path() / "run");
  EXPECT_EQ(r["kind"], "run");
  EXPECT_EQ(r["streams"]["imu.jsonl"]["count"], 2);
  EXPECT_EQ(r["streams"]["imu.jsonl"]["span_s"], 3.5);
  EXPECT_EQ(r["streams"]["scans.jsonl"]["count"], 0);
  EXPECT_THROW(describe_file(dir.path() / "nothing.g2o"), IoError);
  write_text(dir.path() / "x.csv", "1,2\n");
  EXPECT_THROW(describe_file(dir.path() / "x.csv"), IoError);
}

TEST(FileInfo, SharedVictoriaParkIsConnected) {
  RFIDSLAM_REQUIRE_DATASET(path, "posegraph/gtsam_victoria_park.txt");
  const auto j = describe_file(path);
  EXPECT_EQ(j["vertices"]["VERTEX_SE2"], 6969);
  EXPECT_EQ(j["vertices"]["VERTEX_XY"], 151);
  EXPECT_EQ(j["connected"], true);
}

}  // namespace
}  // namespace rfidslam::io
