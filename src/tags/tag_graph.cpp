#include "rfidslam/tags/tag_graph.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <string>

#include "rfidslam/core/errors.hpp"

namespace rfidslam::tags {
namespace {

void require_positive(double value, const char* name, std::string& errors) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    errors += std::string(errors.empty() ? "" : "; ") + name + " must be positive and finite";
  }
}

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

}  // namespace

void TagGraphConfig::validate() const {
  std::string errors;
  require_positive(antenna_along_sigma_m, "antenna_along_sigma_m", errors);
  require_positive(antenna_across_sigma_m, "antenna_across_sigma_m", errors);
  require_positive(min_sigma_m, "min_sigma_m", errors);
  require_positive(min_yaw_sigma_rad, "min_yaw_sigma_rad", errors);
  if (!antenna_offset_m.allFinite()) errors += "; antenna_offset_m must be finite";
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
  config.validate();
  TagGraph out;
  add_tag_vertices(sequences, config, out);
  out.loop_closures = count_loop_closures(sequences);
  const auto first_pose_id = static_cast<std::int64_t>(out.tag_order.size());
  const Vec2 antenna_sigma(config.antenna_along_sigma_m, config.antenna_across_sigma_m);
  const Info2 antenna_info = antenna_sigma.cwiseAbs2().cwiseInverse().asDiagonal();
  const Vec3 floor(config.min_sigma_m, config.min_sigma_m, config.min_yaw_sigma_rad);
  for (const TagPassages& passages : sequences) {
    for (std::size_t k = 0; k < passages.size(); ++k) {
      const TagPassage& p = passages[k];
      const VertexId id{first_pose_id + static_cast<std::int64_t>(out.passage_vertex.size())};
      out.passage_vertex.push_back(id);
      out.graph.add_pose({id, p.pose.pose, out.passage_vertex.size() == 1});
      out.graph.add_edge(graph::PosePointEdge{id, out.tag_vertex.at(p.tag), config.antenna_offset_m,
                                              antenna_info});
      if (k == 0) continue;
      // Relative pose in the earlier passage's frame. g2o's error t2v(Z^-1 Xi^-1 Xj) expresses
      // the translation error in the frame of the measurement's end, i.e. of the later pose:
      // the world-frame covariance accumulated since the earlier passage is rotated into it.
      const Pose2& from = passages[k - 1].pose.pose;
      Mat3 J = Mat3::Identity();
      J.topLeftCorner<2, 2>() = p.pose.pose.rotation().transpose();
      const Cov3 C = J * p.displacement_cov * J.transpose();
      const VertexId previous = out.passage_vertex[out.passage_vertex.size() - 2];
      out.graph.add_edge(
          graph::PoseEdge{previous, id, from.between(p.pose.pose), information_of<3>(C, floor)});
    }
  }
  return out;
}

}  // namespace rfidslam::tags
