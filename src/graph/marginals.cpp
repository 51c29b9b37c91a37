#include "rfidslam/graph/marginals.hpp"

#include <algorithm>
#include <stdexcept>

#include "normal_equations.hpp"

namespace rfidslam::graph {
namespace {

// Right-hand sides per batch, so that dimension x batch doubles stay below ~400 MB.
constexpr double kMaxBatchEntries = 5e7;

struct Request {
  int offset = -1;  // first variable, -1 when fixed
  int size = 0;
};

Request locate(const PoseGraph& graph, const detail::NormalEquations& ne, VertexId id) {
  const auto ref = graph.find(id);
  if (!ref) throw std::invalid_argument("marginal of unknown vertex " + std::to_string(id.value));
  if (ref->kind == VertexRef::Kind::kPose) return {ne.offset_of_pose(ref->index), 3};
  return {ne.offset_of_point(ref->index), 2};
}

}  // namespace

std::vector<Marginal> marginal_covariances(const PoseGraph& graph,
                                           const std::vector<VertexId>& ids) {
  validate_graph(graph);
  const Gauge gauge = choose_gauge(graph);
  if (gauge.unanchored_components > 0) {
    throw std::invalid_argument("marginals: graph has components without a fixed vertex");
  }
  detail::NormalEquations ne(graph, gauge, false, RobustKernel{},
                             LinearSolverType::kBlockCholesky);
  ne.linearize(graph);
  if (ne.dimension() > 0 && !ne.factorize()) {
    throw std::runtime_error("marginals: normal equations are singular");
  }
  std::vector<Request> requests;
  for (VertexId id : ids) requests.push_back(locate(graph, ne, id));

  std::vector<Marginal> out;
  const int dim = ne.dimension();
  const std::size_t batch = static_cast<std::size_t>(
      std::max(1.0, kMaxBatchEntries / std::max(1, dim) / 3.0));
  for (std::size_t first = 0; first < ids.size(); first += batch) {
    const std::size_t last = std::min(ids.size(), first + batch);
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(dim, static_cast<Eigen::Index>(3 * (last - first)));
    for (std::size_t k = first; k < last; ++k) {
      const Request& r = requests[k];
      for (int i = 0; r.offset >= 0 && i < r.size; ++i) {
        rhs(r.offset + i, static_cast<Eigen::Index>(3 * (k - first)) + i) = 1.0;
      }
    }
    const Eigen::MatrixXd x = dim > 0 ? ne.solve(rhs) : rhs;
    for (std::size_t k = first; k < last; ++k) {
      const Request& r = requests[k];
      Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(r.size, r.size);
      if (r.offset >= 0) {
        cov = x.block(r.offset, static_cast<Eigen::Index>(3 * (k - first)), r.size, r.size);
        cov = 0.5 * (cov + cov.transpose()).eval();
      }
      out.push_back({ids[k], cov});
    }
  }
  return out;
}

}  // namespace rfidslam::graph
