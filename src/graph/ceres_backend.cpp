#include "ceres_backend.hpp"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "rfidslam/graph/edge_errors.hpp"

namespace rfidslam::graph::detail {
namespace {

// Wraps to [-pi, pi) for Jets too (the Ceres pose_graph_2d example's NormalizeAngle).
template <typename T>
T normalize_angle(const T& angle) {
  const T two_pi(2.0 * kPi);
  return angle - two_pi * ceres::floor((angle + T(kPi)) / two_pi);
}

// Residual U t2v(Z^-1 X_i^-1 X_j): the same error as pose_edge_error (edge_errors.hpp), written
// again with automatic differentiation so that Ceres checks the analytic Jacobians too.
struct PoseEdgeCost {
  Pose2 z;
  Mat3 sqrt_info;
  template <typename T>
  bool operator()(const T* x_i, const T* x_j, T* residual) const {
    using std::cos;
    using std::sin;
    const T c = cos(x_i[2]);
    const T s = sin(x_i[2]);
    const T dx = x_j[0] - x_i[0];
    const T dy = x_j[1] - x_i[1];
    const T ex = c * dx + s * dy - z.x();
    const T ey = -s * dx + c * dy - z.y();
    const double cz = std::cos(z.yaw());
    const double sz = std::sin(z.yaw());
    Eigen::Matrix<T, 3, 1> e(cz * ex + sz * ey, -sz * ex + cz * ey,
                             normalize_angle(x_j[2] - x_i[2] - T(z.yaw())));
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(residual);
    r = sqrt_info.cast<T>() * e;
    return true;
  }
};

struct PosePointEdgeCost {
  Vec2 z;
  Mat2 sqrt_info;
  template <typename T>
  bool operator()(const T* x, const T* p, T* residual) const {
    using std::cos;
    using std::sin;
    const T c = cos(x[2]);
    const T s = sin(x[2]);
    const T dx = p[0] - x[0];
    const T dy = p[1] - x[1];
    Eigen::Matrix<T, 2, 1> e(c * dx + s * dy - z.x(), -s * dx + c * dy - z.y());
    Eigen::Map<Eigen::Matrix<T, 2, 1>> r(residual);
    r = sqrt_info.cast<T>() * e;
    return true;
  }
};

struct PointEdgeCost {
  Vec2 z;
  Mat2 sqrt_info;
  template <typename T>
  bool operator()(const T* p_i, const T* p_j, T* residual) const {
    Eigen::Matrix<T, 2, 1> e(p_j[0] - p_i[0] - z.x(), p_j[1] - p_i[1] - z.y());
    Eigen::Map<Eigen::Matrix<T, 2, 1>> r(residual);
    r = sqrt_info.cast<T>() * e;
    return true;
  }
};

// DCS as a Ceres loss: rho(s) of robust_kernel.hpp with its first two derivatives.
class DcsLoss final : public ceres::LossFunction {
 public:
  explicit DcsLoss(double phi) : phi_(phi) {}
  void Evaluate(double s, double rho[3]) const override {
    if (s <= phi_) {
      rho[0] = s;
      rho[1] = 1.0;
      rho[2] = 0.0;
      return;
    }
    const double q = s + phi_;
    rho[0] = phi_ * (3.0 * s - phi_) / q;
    rho[1] = 4.0 * phi_ * phi_ / (q * q);
    rho[2] = -8.0 * phi_ * phi_ / (q * q * q);
  }

 private:
  double phi_;
};

// Geman-McClure as a Ceres loss: rho(s) = d s / (d + s) (robust_kernel.hpp).
class GemanMcClureLoss final : public ceres::LossFunction {
 public:
  explicit GemanMcClureLoss(double d) : d_(d) {}
  void Evaluate(double s, double rho[3]) const override {
    const double q = d_ + s;
    rho[0] = d_ * s / q;
    rho[1] = d_ * d_ / (q * q);
    rho[2] = -2.0 * d_ * d_ / (q * q * q);
  }

 private:
  double d_;
};

ceres::LossFunction* make_loss(const RobustKernel& kernel) {
  switch (kernel.type) {
    case RobustKernelType::kNone:
      return nullptr;
    case RobustKernelType::kHuber:
      return new ceres::HuberLoss(kernel.delta);
    case RobustKernelType::kCauchy:
      return new ceres::CauchyLoss(kernel.delta);
    case RobustKernelType::kDcs:
      return new DcsLoss(kernel.delta);
    case RobustKernelType::kGemanMcClure:
    case RobustKernelType::kGnc:  // optimize() runs GNC's stages as Geman-McClure problems
      return new GemanMcClureLoss(kernel.delta);
  }
  return nullptr;
}

/// The parameter blocks: (x, y, yaw) per pose and (x, y) per point.
struct Parameters {
  std::vector<std::array<double, 3>> poses;
  std::vector<std::array<double, 2>> points;
  double* pose(const PoseGraph& g, VertexId id) { return poses[g.find(id)->index].data(); }
  double* point(const PoseGraph& g, VertexId id) { return points[g.find(id)->index].data(); }
};

Parameters copy_in(const PoseGraph& graph) {
  Parameters p;
  for (const PoseVertex& v : graph.poses()) p.poses.push_back({v.pose.x(), v.pose.y(), v.pose.yaw()});
  for (const PointVertex& v : graph.points()) p.points.push_back({v.position.x(), v.position.y()});
  return p;
}

void copy_out(const Parameters& p, PoseGraph& graph) {
  for (std::size_t k = 0; k < p.poses.size(); ++k) {
    graph.poses()[k].pose = Pose2(p.poses[k][0], p.poses[k][1], p.poses[k][2]);
  }
  for (std::size_t k = 0; k < p.points.size(); ++k) {
    graph.points()[k].position = Vec2(p.points[k][0], p.points[k][1]);
  }
}

void add_residuals(const PoseGraph& graph, const RobustKernel& kernel, Parameters& p,
                   ceres::Problem& problem) {
  for (const PoseEdge& e : graph.pose_edges()) {
    const bool exempt = !kernel_applies(kernel, is_sequential(e));
    auto* cost = new ceres::AutoDiffCostFunction<PoseEdgeCost, 3, 3, 3>(
        new PoseEdgeCost{e.measurement, sqrt_information(e.information)});
    problem.AddResidualBlock(cost, exempt ? nullptr : make_loss(kernel), p.pose(graph, e.from),
                             p.pose(graph, e.to));
  }
  for (const PosePointEdge& e : graph.pose_point_edges()) {
    auto* cost = new ceres::AutoDiffCostFunction<PosePointEdgeCost, 2, 3, 2>(
        new PosePointEdgeCost{e.measurement, sqrt_information(e.information)});
    problem.AddResidualBlock(cost, make_loss(kernel), p.pose(graph, e.pose),
                             p.point(graph, e.point));
  }
  for (const PointEdge& e : graph.point_edges()) {
    auto* cost = new ceres::AutoDiffCostFunction<PointEdgeCost, 2, 2, 2>(
        new PointEdgeCost{e.measurement, sqrt_information(e.information)});
    problem.AddResidualBlock(cost, make_loss(kernel), p.point(graph, e.from),
                             p.point(graph, e.to));
  }
}

void hold_fixed(const PoseGraph& graph, const Gauge& gauge, Parameters& p,
                ceres::Problem& problem) {
  for (std::size_t k = 0; k < graph.poses().size(); ++k) {
    if (problem.HasParameterBlock(p.poses[k].data()) &&
        is_fixed(graph, gauge, {VertexRef::Kind::kPose, k})) {
      problem.SetParameterBlockConstant(p.poses[k].data());
    }
  }
  for (std::size_t k = 0; k < graph.points().size(); ++k) {
    if (problem.HasParameterBlock(p.points[k].data()) &&
        is_fixed(graph, gauge, {VertexRef::Kind::kPoint, k})) {
      problem.SetParameterBlockConstant(p.points[k].data());
    }
  }
}

ceres::Solver::Options solver_options(const OptimizerConfig& config) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  switch (config.ceres_sparse) {
    case CeresSparseLibrary::kSuiteSparse:
      options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
      break;
    case CeresSparseLibrary::kEigen:
      options.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
      break;
    case CeresSparseLibrary::kCxSparse:
      options.sparse_linear_algebra_library_type = ceres::CX_SPARSE;
      break;
  }
  options.max_num_iterations = config.max_iterations;
  options.function_tolerance = config.function_tolerance;
  options.parameter_tolerance = config.step_tolerance;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  if (config.solver == SolverType::kDogLeg) {
    options.trust_region_strategy_type = ceres::DOGLEG;
    options.initial_trust_region_radius = config.initial_radius;
  } else {
    // Ceres has no plain Gauss-Newton: "gn" is LM with almost no damping (mu = 1 / radius).
    options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    options.initial_trust_region_radius =
        config.solver == SolverType::kGaussNewton ? 1e12 : 1.0 / config.initial_lambda;
  }
  return options;
}

void fill_result(const ceres::Solver::Summary& summary, OptimizeResult& result) {
  for (const ceres::IterationSummary& it : summary.iterations) {
    if (it.iteration == 0 || !it.step_is_successful) continue;
    ++result.iterations;
    result.log.push_back({result.iterations, 2.0 * it.cost, 2.0 * it.cost, it.step_norm,
                          it.trust_region_radius, 0, it.cumulative_time_in_seconds});
  }
  // Ceres' own timers, in the native back end's phases (the factorisation includes the
  // triangular solves: Ceres times them together).
  result.phases.setup += summary.preprocessor_time_in_seconds;
  result.phases.linearize = summary.residual_evaluation_time_in_seconds +
                            summary.jacobian_evaluation_time_in_seconds;
  result.phases.factorize = summary.linear_solver_time_in_seconds;
  result.initial_cost = 2.0 * summary.initial_cost;  // Ceres minimises 1/2 sum rho
  result.final_cost = 2.0 * summary.final_cost;
  if (summary.termination_type == ceres::CONVERGENCE) {
    result.status = OptimizeStatus::kConverged;
  } else if (summary.termination_type == ceres::NO_CONVERGENCE) {
    result.status = OptimizeStatus::kMaxIterations;
  } else {
    result.status = OptimizeStatus::kNoProgress;
  }
  result.converged = result.status == OptimizeStatus::kConverged;
  if (!result.converged) result.message = "ceres: " + summary.message;
}

}  // namespace

void optimize_ceres(PoseGraph& graph, const OptimizerConfig& config, OptimizeResult& result) {
  const auto t0 = std::chrono::steady_clock::now();
  result.initial_chi2 = chi2(graph);
  Parameters p = copy_in(graph);
  ceres::Problem problem;
  add_residuals(graph, config.robust, p, problem);
  hold_fixed(graph, result.gauge, p, problem);
  result.phases.setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(config), &problem, &summary);
  copy_out(p, graph);
  fill_result(summary, result);
  result.final_chi2 = chi2(graph);
}

}  // namespace rfidslam::graph::detail
