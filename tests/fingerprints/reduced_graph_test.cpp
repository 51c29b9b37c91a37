// The reduced pose graph on a hand-made revisit: a 10 m x 10 m square driven twice, the second
// lap's keyframes closing loops to the first lap's.
#include "rfidslam/fingerprints/reduced_graph.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "rfidslam/fingerprints/pipeline.hpp"
#include "rfidslam/graph/edge_errors.hpp"

namespace rfidslam::fingerprints {
namespace {

/// Pose after `s` metres along the square (corners at 0, 10, 20, 30 m; 40 m per lap),
/// counter-clockwise from the origin heading along x.
Pose2 on_square(double s) {
  const double u = std::fmod(s, 40.0);
  const int side = int(u / 10.0);
  const double r = u - 10.0 * side;
  const double x[] = {r, 10.0, 10.0 - r, 0.0};
  const double y[] = {0.0, r, 10.0, 10.0 - r};
  return Pose2(x[side], y[side], side * kPi / 2);
}

/// Two laps, one fingerprint per metre (81), odometry = truth; loops (41 + k) -> (1 + k) for
/// k = 0, 5, .., 35: the later node 1 m past a keyframe of lap 2, the earlier 1 m past lap 1's.
struct Revisit {
  std::vector<Fingerprint> f = std::vector<Fingerprint>(81);
  std::vector<LoopClosure> loops;
  FingerprintConfig config;
  std::vector<std::size_t> keys;
  Revisit() {
    for (std::size_t k = 0; k < f.size(); ++k) {
      f[k].odometry.travel_m = double(k);
      f[k].odometry.pose = on_square(double(k));
    }
    for (std::size_t k = 0; k <= 35; k += 5) {
      loops.push_back({.candidate = {.i = 41 + k, .j = 1 + k, .posterior = 1.0},
                       .covariance = Vec3(0.01, 0.01, 0.001).asDiagonal()});
    }
    config.graph_keyframe_spacing_m = 5.0;
    keys = keyframes(f, config);
  }
  graph::PoseGraph keyframe_graph() const { return build_keyframe_graph(f, loops, keys, config); }
};

TEST(ReducedGraph, SecondLapKeyframesJoinTheFirstLapsPlacesByHand) {
  const Revisit r;
  ASSERT_EQ(r.keys.size(), 17u);  // 0, 5, .., 80
  const graph::PoseGraph g = r.keyframe_graph();
  const std::vector<KeyframePlace> places = assign_places(g, r.loops.size());
  ASSERT_EQ(places.size(), 17u);
  for (std::size_t n = 0; n < 8; ++n) {  // lap 1, keyframes 0 .. 35: places of their own
    EXPECT_FALSE(places[n].merged) << n;
    EXPECT_EQ(places[n].place, n);
  }
  // Loop 41 + k -> 1 + k moves to keyframes 40 + k -> k (both 1 m off, the same way): the
  // offset is the identity and the covariance the loop edge's, the table's 0.01 plus one 1 m
  // step at each end (2 x 0.05^2).
  for (std::size_t n = 8; n < 16; ++n) {
    EXPECT_TRUE(places[n].merged) << n;
    EXPECT_EQ(places[n].place, n - 8);
    EXPECT_TRUE(is_near(places[n].offset, Pose2::identity(), 1e-12)) << n;
    EXPECT_NEAR(places[n].covariance(0, 0), 0.01 + 2.0 * 0.05 * 0.05, 1e-9);
  }
  EXPECT_FALSE(places[16].merged);  // keyframe 80 has no loop
  const graph::PoseGraph reduced = build_reduced_graph(g, places);
  EXPECT_EQ(reduced.poses().size(), 9u);  // lap 1's 8 and keyframe 80
  // 16 odometry edges and 8 loops; the loops join keyframes of one place and are dropped.
  ASSERT_EQ(g.pose_edges().size(), 24u);
  ASSERT_EQ(reduced.pose_edges().size(), 16u);
  // Lap 2's 40 -> 45 lies on places 0 -> 1: the same 5 m, covariance + both offsets'.
  const graph::PoseEdge& e = reduced.pose_edges()[8];
  EXPECT_EQ(e.from, VertexId{0});
  EXPECT_EQ(e.to, VertexId{5});
  EXPECT_TRUE(is_near(e.measurement, Pose2(5.0, 0.0, 0.0), 1e-12));
  const double odometry_var = 5.0 * 0.05 * 0.05;
  const double offset_var = 0.01 + 2.0 * 0.05 * 0.05;
  EXPECT_NEAR(1.0 / e.information(0, 0), odometry_var + 2.0 * offset_var, 1e-9);
  // Lap 1's 35 -> 40 now ends at place 0 (keyframe 40 joined it): 35 m -> 40 m = 0 m.
  const graph::PoseEdge& close = reduced.pose_edges()[7];
  EXPECT_EQ(close.to, VertexId{0});
  EXPECT_TRUE(is_near(close.measurement, on_square(35.0).between(on_square(0.0)), 1e-12));
}

TEST(ReducedGraph, RecoversADriftingSecondLapAsTheKeyframeGraphDoes) {
  Revisit r;
  // Lap 2's odometry turns 0.01 rad per metre too much: 0.4 rad and metres off after the lap.
  for (std::size_t k = 41; k < r.f.size(); ++k) {
    const Pose2 truth_step = on_square(double(k - 1)).between(on_square(double(k)));
    r.f[k].odometry.pose = r.f[k - 1].odometry.pose *
                           Pose2(truth_step.translation(), truth_step.yaw() + 0.01);
  }
  graph::PoseGraph full = r.keyframe_graph();
  graph::PoseGraph kept = full;
  graph::optimize(full, r.config.optimizer);
  const std::vector<KeyframePlace> places = assign_places(kept, r.loops.size());
  graph::PoseGraph reduced = build_reduced_graph(kept, places);
  graph::optimize(reduced, r.config.optimizer);
  place_keyframes(reduced, places, kept);
  const double placed = graph::chi2(kept);
  const double relaxed = relax_keyframes(kept, 2);
  EXPECT_LT(relaxed, placed);  // the sweeps move the keyframes towards the optimum
  EXPECT_GE(relaxed, graph::chi2(full) - 1e-9);  // which the full solve reaches
  double worst_full = 0.0;
  double worst_reduced = 0.0;
  for (std::size_t n = 0; n < r.keys.size(); ++n) {
    const Vec2 truth = on_square(double(r.keys[n])).translation();
    worst_full = std::max(worst_full, (full.poses()[n].pose.translation() - truth).norm());
    worst_reduced = std::max(worst_reduced, (kept.poses()[n].pose.translation() - truth).norm());
  }
  const Vec2 odometry_end = r.f.back().odometry.pose.translation();
  EXPECT_GT((odometry_end - on_square(80.0).translation()).norm(), 1.0);  // it needs the loops
  EXPECT_LT(worst_reduced, worst_full + 0.05) << "full " << worst_full;
}

}  // namespace
}  // namespace rfidslam::fingerprints
