#include "rfidslam/tags/tag_graph.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/tracking/pose_filter.hpp"
#include "config_check.hpp"

namespace rfidslam::tags {
namespace {

// Information of a covariance whose eigenvalues are floored (the tracker may report zero
// uncertainty for some motions, e.g. a stationary robot).
template <int N>
Eigen::Matrix<double, N, N> information_of(Eigen::Matrix<double, N, N> cov,
                                           const Eigen::Matrix<double, N, 1>& floor_sigma) {
  for (int i = 0; i < N; ++i) cov(i, i) += floor_sigma(i) * floor_sigma(i);
  using Matrix = Eigen::Matrix<double, N, N>;
  Matrix info = cov.ldlt().solve(Matrix::Identity());
  return (0.5 * (info + info.transpose())).eval();
}

Vec2 antenna_position(const TagPassage& p, const TagGraphConfig& config) {
  return p.pose.pose.act(config.antenna_offset_m);
}

// Adds one XY vertex per distinct tag, in order of first passage, at its first reading.
void add_tag_vertices(const std::vector<TagPassages>& sequences,
                      const TagGraphConfig& config,
                      TagGraph& out) {
  for (const TagPassages& passages : sequences) {
    for (const TagPassage& p : passages) {
      if (out.tag_vertex.contains(p.tag)) {
        continue;
      }
      const VertexId id{static_cast<std::int64_t>(out.tag_order.size())};
      out.tag_vertex[p.tag] = id;
      out.tag_order.push_back(p.tag);
      out.graph.add_point({id, antenna_position(p, config), false});
    }
  }
}

// A passage closes a loop when its tag was passed before, other than just before by the same
// robot (a tag of another robot's sequence closes a loop between the two).
std::size_t count_loop_closures(const std::vector<TagPassages>& sequences) {
  std::unordered_map<TagId, std::size_t> last_seen;  // global passage counter
  std::size_t loops = 0;
  std::size_t counter = 0;
  for (const TagPassages& passages : sequences) {
    for (std::size_t k = 0; k < passages.size(); ++k, ++counter) {
      const auto it = last_seen.find(passages[k].tag);
      if (it != last_seen.end() && !(k > 0 && it->second + 1 == counter)) ++loops;
      last_seen[passages[k].tag] = counter;
    }
  }
  return loops;
}

// A vertex of a sequence's chain: a passage or a keyframe (index into its list), in time order.
struct ChainNode {
  bool passage = true;
  std::size_t index = 0;
  double t_s = 0.0;
  Pose2 pose;
  Cov3 cov_since_tag = Cov3::Zero();  // covariance since the previous passage
};

std::vector<ChainNode> chain_of(const TagPassages& passages,
                                const std::vector<LoopKeyframe>& keyframes) {
  std::vector<ChainNode> chain;
  for (std::size_t k = 0; k < passages.size(); ++k) {
    chain.push_back({true, k, passages[k].t_s, passages[k].pose.pose, passages[k].displacement_cov});
  }
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    chain.push_back({false, k, keyframes[k].t_s, keyframes[k].tracked, keyframes[k].cov_since_tag});
  }
  std::stable_sort(chain.begin(), chain.end(),
                   [](const ChainNode& a, const ChainNode& b) { return a.t_s < b.t_s; });
  return chain;
}

// A covariance whose translation part is in the frame that `end` is expressed in, rotated into
// the frame of `end` itself (g2o's error t2v(Z^-1 Xu^-1 Xv) expresses the translation error in
// the frame of the measurement's end).
Cov3 in_end_frame(const Cov3& c, const Pose2& end) {
  Mat3 J = Mat3::Identity();
  J.topLeftCorner<2, 2>() = end.rotation().transpose();
  return J * c * J.transpose();
}

// Positive semi-definite part of a symmetric matrix.
Cov3 positive_part(const Cov3& c) {
  const Eigen::SelfAdjointEigenSolver<Mat3> es(0.5 * (c + c.transpose()));
  const Vec3 values = es.eigenvalues().cwiseMax(0.0);
  return es.eigenvectors() * values.asDiagonal() * es.eigenvectors().transpose();
}

// The SE(2) edge between consecutive chain vertices u -> v: relative pose in u's frame. The
// covariance since the previous passage at v, minus u's carried to v when u is a keyframe
// (l_v = l_u (+) r, so C_v = J_a C_u J_a^T + C_r); rotated into the frame of v (g2o's error
// t2v(Z^-1 Xu^-1 Xv) expresses the translation error in the measurement's end frame).
void add_chain_edge(const ChainNode& u, const ChainNode& v, VertexId from, VertexId to,
                    const TagGraphConfig& config, TagGraph& out) {
  Cov3 C = v.cov_since_tag;
  if (!u.passage) {
    Mat3 J_a;
    tracking::compose_additive(u.pose.vector(), u.pose.between(v.pose).vector(), &J_a);
    C = positive_part(v.cov_since_tag - J_a * u.cov_since_tag * J_a.transpose());
  }
  C = in_end_frame(C, v.pose);
  const Vec3 floor(config.min_sigma_m, config.min_sigma_m, config.min_yaw_sigma_rad);
  out.graph.add_edge(graph::PoseEdge{from, to, u.pose.between(v.pose), information_of<3>(C, floor)});
}

}  // namespace

void TagGraphConfig::validate() const {
  std::string errors;
  require_positive(antenna_along_sigma_m, "antenna_along_sigma_m", errors);
  require_positive(antenna_across_sigma_m, "antenna_across_sigma_m", errors);
  require_positive(min_sigma_m, "min_sigma_m", errors);
  require_positive(min_yaw_sigma_rad, "min_yaw_sigma_rad", errors);
  if (!antenna_offset_m.allFinite()) add_error("antenna_offset_m must be finite", errors);
  if (!errors.empty()) throw ConfigError("TagGraphConfig: " + errors);
}

Cov2 antenna_covariance(double yaw_rad, const TagGraphConfig& config) {
  const Mat2 R = Pose2(0.0, 0.0, yaw_rad).rotation();
  const Vec2 sigma(config.antenna_along_sigma_m, config.antenna_across_sigma_m);
  return R * sigma.cwiseAbs2().asDiagonal() * R.transpose();
}

TagGraph build_linear_tag_graph(const TagPassages& passages, const TagGraphConfig& config) {
  return build_linear_tag_graph(std::vector<TagPassages>{passages}, config);
}

TagGraph build_nonlinear_tag_graph(const TagPassages& passages, const TagGraphConfig& config) {
  return build_nonlinear_tag_graph(std::vector<TagPassages>{passages}, config);
}

TagGraph build_linear_tag_graph(const std::vector<TagPassages>& sequences,
                                const TagGraphConfig& config) {
  config.validate();
  TagGraph out;
  add_tag_vertices(sequences, config, out);
  out.loop_closures = count_loop_closures(sequences);
  for (const TagPassages& passages : sequences) {
    for (std::size_t k = 1; k < passages.size(); ++k) {
      const TagPassage& a = passages[k - 1];
      const TagPassage& b = passages[k];
      if (a.tag == b.tag) {
        ++out.skipped_edges;
        continue;
      }
      // D_ij = l_j - l_i with C_ij = Sigma_xy + A_i + A_j (the antenna's extent at both ends).
      const Cov2 C = b.displacement_cov.topLeftCorner<2, 2>() +
                     antenna_covariance(a.pose.pose.yaw(), config) +
                     antenna_covariance(b.pose.pose.yaw(), config);
      out.graph.add_edge(
          graph::PointEdge{out.tag_vertex.at(a.tag), out.tag_vertex.at(b.tag),
                           antenna_position(b, config) - antenna_position(a, config),
                           information_of<2>(C, Vec2::Constant(config.min_sigma_m))});
    }
  }
  if (!out.tag_order.empty()) out.graph.set_fixed(out.tag_vertex.at(out.tag_order.front()));
  return out;
}

TagGraph build_nonlinear_tag_graph(const std::vector<TagPassages>& sequences,
                                   const TagGraphConfig& config) {
  return build_nonlinear_tag_graph(sequences, {}, config);
}

TagGraph build_nonlinear_tag_graph(const std::vector<TagPassages>& sequences,
                                   const std::vector<SequenceLoops>& loops,
                                   const TagGraphConfig& config) {
  config.validate();
  if (!loops.empty() && loops.size() != sequences.size()) {
    throw std::invalid_argument("build_nonlinear_tag_graph: loops for " +
                                std::to_string(loops.size()) + " of " +
                                std::to_string(sequences.size()) + " sequences");
  }
  TagGraph out;
  add_tag_vertices(sequences, config, out);
  out.loop_closures = count_loop_closures(sequences);
  std::int64_t next_id = static_cast<std::int64_t>(out.tag_order.size());
  const Vec2 antenna_sigma(config.antenna_along_sigma_m, config.antenna_across_sigma_m);
  const Info2 antenna_info = antenna_sigma.cwiseAbs2().cwiseInverse().asDiagonal();
  for (std::size_t s = 0; s < sequences.size(); ++s) {
    const SequenceLoops none;
    const SequenceLoops& sl = loops.empty() ? none : loops[s];
    const std::vector<ChainNode> chain = chain_of(sequences[s], sl.keyframes);
    out.keyframe_vertex.emplace_back(sl.keyframes.size(), VertexId{0});
    for (std::size_t c = 0; c < chain.size(); ++c) {
      const ChainNode& n = chain[c];
      const VertexId id{next_id++};
      const bool gauge = out.graph.poses().empty();  // the first passage
      if (n.passage) {
        out.passage_vertex.push_back(id);
        out.graph.add_pose({id, n.pose, gauge});
        out.graph.add_edge(graph::PosePointEdge{id, out.tag_vertex.at(sequences[s][n.index].tag),
                                                config.antenna_offset_m, antenna_info});
      } else {
        out.keyframe_vertex.back()[n.index] = id;
        out.graph.add_pose({id, n.pose, gauge});
      }
      if (c > 0) add_chain_edge(chain[c - 1], n, VertexId{id.value - 1}, id, config, out);
    }
    out.laser_loop_edges.emplace_back();
    for (const LaserLoop& loop : sl.loops) {
      // The match's covariance is of the pose of `to` in the frame of `from`.
      const Cov3 C = in_end_frame(loop.relative.cov, loop.relative.pose);
      out.laser_loop_edges.back().push_back(out.graph.pose_edges().size());
      out.graph.add_edge(graph::PoseEdge{out.keyframe_vertex.back().at(loop.from),
                                         out.keyframe_vertex.back().at(loop.to),
                                         loop.relative.pose,
                                         information_of<3>(C, Vec3::Zero())});
    }
  }
  return out;
}

}  // namespace rfidslam::tags
