#include "rfidslam/graph/initialization.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

#include <Eigen/LU>
#include <Eigen/SparseCholesky>

#include "rfidslam/core/angle.hpp"
#include "rfidslam/graph/linear_solve.hpp"

namespace rfidslam::graph {
namespace {

/// A pose edge's ends as indices into graph.poses().
struct EdgeEnds {
  std::size_t from = 0;
  std::size_t to = 0;
};

std::vector<EdgeEnds> edge_ends(const PoseGraph& g) {
  std::vector<EdgeEnds> ends;
  ends.reserve(g.pose_edges().size());
  for (const PoseEdge& e : g.pose_edges()) {
    ends.push_back({g.find(e.from)->index, g.find(e.to)->index});
  }
  return ends;
}

/// Poses composed along the spanning tree, with the yaw unwrapped (summed, not wrapped).
struct TreeEstimate {
  std::vector<Pose2> pose;
  std::vector<double> yaw;
  std::vector<bool> reached;
  std::vector<bool> root;  ///< the optimiser's gauge: fixed, or the first when none is
};

TreeEstimate compose_along_spanning_tree(const PoseGraph& g, const std::vector<EdgeEnds>& ends) {
  const std::vector<PoseVertex>& v = g.poses();
  const std::vector<PoseEdge>& edges = g.pose_edges();
  const std::size_t n = v.size();
  std::vector<std::vector<std::size_t>> incident(n);
  std::vector<double> cost(edges.size());
  for (std::size_t e = 0; e < edges.size(); ++e) {
    incident[ends[e].from].push_back(e);
    incident[ends[e].to].push_back(e);
    const Mat3 cov = edges[e].information.inverse();
    cost[e] = std::max(cov(0, 0) + cov(1, 1), 1e-12);
  }
  TreeEstimate t{std::vector<Pose2>(n), std::vector<double>(n, 0.0), std::vector<bool>(n, false),
                 std::vector<bool>(n, false)};
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  const bool none_fixed = std::none_of(v.begin(), v.end(), [](const PoseVertex& x) { return x.fixed; });
  for (std::size_t k = 0; k < n; ++k) {
    if (!v[k].fixed && !(k == 0 && none_fixed)) continue;
    t.root[k] = t.reached[k] = true;
    dist[k] = 0.0;
    t.pose[k] = v[k].pose;
    t.yaw[k] = v[k].pose.yaw();
    queue.emplace(0.0, k);
  }
  while (!queue.empty()) {
    const auto [d, k] = queue.top();
    queue.pop();
    if (d > dist[k]) continue;
    for (const std::size_t e : incident[k]) {
      const bool forward = ends[e].from == k;  // X_to = X_from Z
      const std::size_t o = forward ? ends[e].to : ends[e].from;
      if (d + cost[e] >= dist[o]) continue;
      dist[o] = d + cost[e];
      const Pose2& z = edges[e].measurement;
      t.pose[o] = forward ? t.pose[k] * z : t.pose[k] * z.inverse();
      t.yaw[o] = t.yaw[k] + (forward ? 1.0 : -1.0) * z.yaw();
      t.reached[o] = true;
      queue.emplace(dist[o], o);
    }
  }
  return t;
}

/// min sum_e w_e (yaw_to - yaw_from - z_e - 2 pi k_e)^2 over the reached vertices that are not
/// roots, k_e from the tree's yaws, w_e the edge's yaw information; yaws kept if singular.
void solve_orientations(const PoseGraph& g, const std::vector<EdgeEnds>& ends, TreeEstimate& t) {
  const std::size_t n = t.yaw.size();
  std::vector<int> column(n, -1);
  int free = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (t.reached[k] && !t.root[k] && !g.poses()[k].fixed) column[k] = free++;
  }
  if (free == 0) return;
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(free);
  for (std::size_t e = 0; e < ends.size(); ++e) {
    const int cf = column[ends[e].from];
    const int ct = column[ends[e].to];
    const double yf = t.yaw[ends[e].from];
    const double yt = t.yaw[ends[e].to];
    const double z = g.pose_edges()[e].measurement.yaw();
    const double r = z + 2.0 * kPi * std::round((yt - yf - z) / (2.0 * kPi));
    const double w = g.pose_edges()[e].information(2, 2);
    if (ct >= 0) {
      triplets.emplace_back(ct, ct, w);
      rhs[ct] += w * (r + (cf < 0 ? yf : 0.0));
    }
    if (cf >= 0) {
      triplets.emplace_back(cf, cf, w);
      rhs[cf] -= w * (r - (ct < 0 ? yt : 0.0));
    }
    if (ct >= 0 && cf >= 0) {
      triplets.emplace_back(ct, cf, -w);
      triplets.emplace_back(cf, ct, -w);
    }
  }
  Eigen::SparseMatrix<double> h(free, free);
  h.setFromTriplets(triplets.begin(), triplets.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(h);
  if (ldlt.info() != Eigen::Success) return;
  const Eigen::VectorXd theta = ldlt.solve(rhs);
  for (std::size_t k = 0; k < n; ++k) {
    if (column[k] >= 0) t.yaw[k] = theta[column[k]];
  }
}

}  // namespace

void initialize_orientation_first(PoseGraph& graph) {
  if (graph.poses().empty()) return;
  const std::vector<EdgeEnds> ends = edge_ends(graph);
  TreeEstimate t = compose_along_spanning_tree(graph, ends);
  solve_orientations(graph, ends, t);
  std::vector<PoseVertex>& v = graph.poses();
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!v[k].fixed && t.reached[k]) v[k].pose = Pose2(t.pose[k].translation(), t.yaw[k]);
  }
  solve_linear_positions(graph);
}

}  // namespace rfidslam::graph
