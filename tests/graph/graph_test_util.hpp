// Helpers for the graph tests: small hand-made graphs, landmarks for synthetic worlds,
// trajectory comparison.
#pragma once

#include <cmath>
#include <random>

#include "rfidslam/graph/pose_graph.hpp"
#include "rfidslam/graph/synthetic.hpp"

namespace rfidslam::graph::testing {

/// Adds `count` landmarks on a line beside the path, each seen by the nearest few poses.
inline void add_landmarks(SyntheticGraph& s, int count, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, 0.05);
  const std::int64_t first_id = static_cast<std::int64_t>(s.graph.vertex_count());
  const std::size_t n = s.truth.size();
  for (int l = 0; l < count; ++l) {
    const std::size_t anchor = (static_cast<std::size_t>(l) * n) / static_cast<std::size_t>(count);
    const Vec2 truth = s.truth[anchor].translation() + Vec2(0.3, 0.7);
    const VertexId id{first_id + l};
    s.graph.add_point({id, s.graph.poses()[anchor].pose * Vec2(s.truth[anchor].inverse() * truth)});
    s.truth_points.push_back(truth);
    for (std::size_t k = anchor; k < std::min(n, anchor + 3); ++k) {
      const Vec2 z = s.truth[k].inverse() * truth + Vec2(noise(rng), noise(rng));
      s.graph.add_edge(PosePointEdge{s.graph.poses()[k].id, id, z, 400.0 * Info2::Identity()});
    }
  }
}

/// RMS translation difference between the poses of two graphs with the same vertices.
inline double rms_translation_difference(const PoseGraph& a, const PoseGraph& b) {
  double sum = 0.0;
  for (std::size_t k = 0; k < a.poses().size(); ++k) {
    sum += (a.poses()[k].pose.translation() - b.poses()[k].pose.translation()).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(std::max<std::size_t>(1, a.poses().size())));
}

inline double max_pose_difference(const PoseGraph& a, const PoseGraph& b) {
  double m = 0.0;
  for (std::size_t k = 0; k < a.poses().size(); ++k) {
    const Pose2& p = a.poses()[k].pose;
    const Pose2& q = b.poses()[k].pose;
    m = std::max({m, (p.translation() - q.translation()).norm(), std::abs(wrap_angle(p.yaw() - q.yaw()))});
  }
  for (std::size_t k = 0; k < a.points().size(); ++k) {
    m = std::max(m, (a.points()[k].position - b.points()[k].position).norm());
  }
  return m;
}

/// Adds 10 % false loop closures: random pose pairs more than one apart, random relative poses
/// within 5 m, with the information of an existing loop closure (as in Vertigo's benchmarks).
inline PoseGraph with_false_loops(const PoseGraph& clean, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, clean.poses().size() - 1);
  std::uniform_real_distribution<double> offset(-5.0, 5.0);
  std::uniform_real_distribution<double> yaw(-kPi, kPi);
  Info3 loop_info = clean.pose_edges().back().information;
  for (const PoseEdge& e : clean.pose_edges()) {
    if (e.to.value != e.from.value + 1) loop_info = e.information;
  }
  PoseGraph g = clean;
  const std::size_t count = clean.pose_edges().size() / 10;
  for (std::size_t k = 0; k < count;) {
    const std::size_t i = pick(rng);
    const std::size_t j = pick(rng);
    if ((i > j ? i - j : j - i) <= 1) continue;
    g.add_edge(PoseEdge{clean.poses()[i].id, clean.poses()[j].id,
                        Pose2(offset(rng), offset(rng), yaw(rng)), loop_info});
    ++k;
  }
  return g;
}

/// RMS distance of a graph's poses from their centroid: the size of the trajectory.
inline double rms_extent(const PoseGraph& g) {
  Vec2 centroid = Vec2::Zero();
  for (const PoseVertex& v : g.poses()) centroid += v.pose.translation();
  centroid /= static_cast<double>(std::max<std::size_t>(1, g.poses().size()));
  double sum = 0.0;
  for (const PoseVertex& v : g.poses()) sum += (v.pose.translation() - centroid).squaredNorm();
  return std::sqrt(sum / static_cast<double>(std::max<std::size_t>(1, g.poses().size())));
}

/// Three poses on the x axis: 0 -> 1 and 1 -> 2 measure 1 m, the loop 0 -> 2 measures 2.3 m.
/// With identity information the optimum is x1 = 1.1, x2 = 2.2 (pose 0 is the gauge).
inline PoseGraph three_pose_line() {
  PoseGraph g;
  g.add_pose({VertexId{0}, Pose2(0, 0, 0)});
  g.add_pose({VertexId{1}, Pose2(0.8, 0.1, 0.05)});
  g.add_pose({VertexId{2}, Pose2(2.5, -0.2, -0.1)});
  g.add_edge(PoseEdge{VertexId{0}, VertexId{1}, Pose2(1, 0, 0)});
  g.add_edge(PoseEdge{VertexId{1}, VertexId{2}, Pose2(1, 0, 0)});
  g.add_edge(PoseEdge{VertexId{0}, VertexId{2}, Pose2(2.3, 0, 0)});
  return g;
}

}  // namespace rfidslam::graph::testing
