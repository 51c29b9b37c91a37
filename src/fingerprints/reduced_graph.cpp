// The reduced pose graph of a keyframe graph: revisits join the places of earlier keyframes.
#include "rfidslam/fingerprints/reduced_graph.hpp"

#include <limits>
#include <stdexcept>
#include <utility>

#include <Eigen/Cholesky>

#include "rfidslam/fingerprints/pipeline.hpp"
#include "rfidslam/graph/edge_errors.hpp"

namespace rfidslam::fingerprints {
namespace {

/// Positions (in poses()) of each pose edge's ends.
std::vector<std::pair<std::size_t, std::size_t>> edge_ends(const graph::PoseGraph& g) {
  std::vector<std::pair<std::size_t, std::size_t>> ends;
  ends.reserve(g.pose_edges().size());
  for (const graph::PoseEdge& e : g.pose_edges()) {
    ends.emplace_back(g.find(e.from)->index, g.find(e.to)->index);
  }
  return ends;
}

void require_places_of(const graph::PoseGraph& g, const std::vector<KeyframePlace>& places) {
  if (places.size() != g.poses().size()) {
    throw std::invalid_argument("reduced graph: one place per keyframe vertex needed");
  }
}

}  // namespace

std::vector<KeyframePlace> assign_places(const graph::PoseGraph& keyframe_graph,
                                         std::size_t loops) {
  const std::vector<graph::PoseEdge>& edges = keyframe_graph.pose_edges();
  if (loops > edges.size()) throw std::invalid_argument("assign_places: more loops than edges");
  const auto ends = edge_ends(keyframe_graph);
  const std::size_t n = keyframe_graph.poses().size();
  // Loop edges by their later keyframe, in edge order.
  std::vector<std::vector<std::size_t>> into(n);
  for (std::size_t e = edges.size() - loops; e < edges.size(); ++e) {
    if (ends[e].first < ends[e].second) into[ends[e].second].push_back(e);
  }
  std::vector<KeyframePlace> places(n);
  for (std::size_t a = 0; a < n; ++a) {
    places[a].place = a;
    double best = std::numeric_limits<double>::infinity();
    for (const std::size_t e : into[a]) {
      const KeyframePlace& from = places[ends[e].first];
      const Cov3 cov = from.covariance + symmetric_inverse(edges[e].information);
      if (!(cov.trace() < best)) continue;
      best = cov.trace();
      places[a] = {.place = from.place,
                   .offset = from.offset * edges[e].measurement,
                   .covariance = cov,
                   .merged = true};
    }
  }
  return places;
}

graph::PoseGraph build_reduced_graph(const graph::PoseGraph& keyframe_graph,
                                     const std::vector<KeyframePlace>& places) {
  require_places_of(keyframe_graph, places);
  graph::PoseGraph reduced;
  for (std::size_t n = 0; n < places.size(); ++n) {
    if (!places[n].merged) reduced.add_pose(keyframe_graph.poses()[n]);
  }
  const auto ends = edge_ends(keyframe_graph);
  for (std::size_t e = 0; e < ends.size(); ++e) {
    const KeyframePlace& u = places[ends[e].first];
    const KeyframePlace& v = places[ends[e].second];
    if (u.place == v.place) continue;
    const graph::PoseEdge& edge = keyframe_graph.pose_edges()[e];
    // (T_pu O_u)^-1 (T_pv O_v) = z  <=>  T_pu^-1 T_pv = O_u z O_v^-1.
    reduced.add_edge({.from = keyframe_graph.poses()[u.place].id,
                      .to = keyframe_graph.poses()[v.place].id,
                      .measurement = u.offset * edge.measurement * v.offset.inverse(),
                      .information = symmetric_inverse(symmetric_inverse(edge.information) +
                                                       u.covariance + v.covariance)});
  }
  return reduced;
}

void place_keyframes(const graph::PoseGraph& reduced, const std::vector<KeyframePlace>& places,
                     graph::PoseGraph& keyframe_graph) {
  require_places_of(keyframe_graph, places);
  std::vector<graph::PoseVertex>& poses = keyframe_graph.poses();
  for (std::size_t n = 0; n < places.size(); ++n) {
    poses[n].pose = reduced.pose(poses[places[n].place].id).pose * places[n].offset;
  }
}

double relax_keyframes(graph::PoseGraph& keyframe_graph, std::size_t sweeps) {
  const std::vector<graph::PoseEdge>& edges = keyframe_graph.pose_edges();
  std::vector<graph::PoseVertex>& poses = keyframe_graph.poses();
  const auto ends = edge_ends(keyframe_graph);
  std::vector<std::vector<std::size_t>> incident(poses.size());
  for (std::size_t e = 0; e < ends.size(); ++e) {
    incident[ends[e].first].push_back(e);
    incident[ends[e].second].push_back(e);
  }
  for (std::size_t s = 0; s < sweeps; ++s) {
    for (std::size_t v = 0; v < poses.size(); ++v) {
      if (poses[v].fixed) continue;
      Mat3 h = Mat3::Zero();
      Vec3 b = Vec3::Zero();
      for (const std::size_t e : incident[v]) {
        Mat3 j_from;
        Mat3 j_to;
        const Vec3 error = graph::pose_edge_error(poses[ends[e].first].pose,
                                                  poses[ends[e].second].pose,
                                                  edges[e].measurement, &j_from, &j_to);
        const Mat3& j = ends[e].first == v ? j_from : j_to;
        h += j.transpose() * edges[e].information * j;
        b += j.transpose() * edges[e].information * error;
      }
      const Vec3 step = -h.ldlt().solve(b);
      const Pose2& p = poses[v].pose;
      poses[v].pose = Pose2(p.translation() + step.head<2>(), p.yaw() + step.z());
    }
  }
  return graph::chi2(keyframe_graph);
}

}  // namespace rfidslam::fingerprints
