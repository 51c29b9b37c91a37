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
