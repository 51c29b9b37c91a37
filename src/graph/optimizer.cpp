#include "rfidslam/graph/optimizer.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ceres_backend.hpp"
#include "normal_equations.hpp"
#include "rfidslam/core/errors.hpp"
#include "rfidslam/graph/edge_errors.hpp"

namespace rfidslam::graph {
namespace {

using detail::Evaluation;
using detail::NormalEquations;
using Clock = std::chrono::steady_clock;

// LM gives up when lambda exceeds this; dog-leg when the radius falls below this * |x|.
constexpr double kMaxLambda = 1e16;
constexpr double kMinRelativeRadius = 1e-14;
// LM's tests on the relative decrease and on the step size mean convergence only when the step
// was damped at most this much (relative lambda): a heavily damped step is small and decreases
// the cost little wherever it is.
constexpr double kConvergedLambda = 1.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// A copy of the estimate, to undo a rejected step.
struct Snapshot {
  std::vector<PoseVertex> poses;
  std::vector<PointVertex> points;
  explicit Snapshot(const PoseGraph& g) : poses(g.poses()), points(g.points()) {}
  void restore(PoseGraph& g) const {
    g.poses() = poses;
    g.points() = points;
  }
};

/// State shared by the three solvers: the equations, the clock, the result being built.
class Run {
 public:
  Run(PoseGraph& graph, const OptimizerConfig& config, OptimizeResult& result, Clock::time_point t0)
      : graph_(graph), config_(config), result_(result), t0_(t0),
        ne_(graph, result.gauge, false, config.robust, config.linear_solver) {
    result_.phases.setup = seconds_since(t0);
    current_ = linearize();
    result_.initial_chi2 = current_.chi2;
    result_.initial_cost = current_.cost;
  }

  bool nothing_to_optimize() const { return ne_.dimension() == 0; }
  void gauss_newton();
  void levenberg_marquardt();
  void dog_leg();
  bool short_gauss_newton_step(double length, int& rejected);
  void solve_with(SolverType solver) {
    switch (solver) {
      case SolverType::kGaussNewton:
        return gauss_newton();
      case SolverType::kLevenbergMarquardt:
        return levenberg_marquardt();
      case SolverType::kDogLeg:
        return dog_leg();
    }
  }
  void finish() {
    result_.final_chi2 = current_.chi2;
    result_.final_cost = current_.cost;
    result_.converged = result_.status == OptimizeStatus::kConverged ||
                        result_.status == OptimizeStatus::kNothingToOptimize;
  }

 private:
  Evaluation linearize() {
    const Clock::time_point t = Clock::now();
    const Evaluation ev = ne_.linearize(graph_);
    result_.phases.linearize += seconds_since(t);
    return ev;
  }
  bool factorize(double lambda) {
    const Clock::time_point t = Clock::now();
    const bool ok = ne_.factorize(lambda);
    result_.phases.factorize += seconds_since(t);
    if (!ok) stop(OptimizeStatus::kSingular, "normal equations are singular: some vertex is "
                                             "under-constrained");
    return ok;
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) {
    const Clock::time_point t = Clock::now();
    Eigen::VectorXd x = ne_.solve(rhs);
    result_.phases.solve += seconds_since(t);
    return x;
  }
  void stop(OptimizeStatus status, std::string message) {
    result_.status = status;
    result_.message = std::move(message);
  }
  bool step_is_small(double step_norm) const {
    const double tol = config_.step_tolerance;
    return step_norm <= tol * (ne_.state_norm(graph_) + tol);
  }
  // Records an accepted step; true when the cost decrease or the step size says converged
  // (never for a step that was shortened by damping or a trust region: may_converge false).
  bool accept(const Evaluation& next, double step_norm, double damping, int rejected,
              bool may_converge = true) {
    const double decrease = current_.cost - next.cost;
    current_ = next;
    ++result_.iterations;
    result_.log.push_back({result_.iterations, next.chi2, next.cost, step_norm, damping, rejected,
                           seconds_since(t0_)});
    if (!may_converge) return false;
    if (std::abs(decrease) <= config_.function_tolerance * std::max(current_.cost + decrease, 1e-300) ||
        step_is_small(step_norm)) {
      stop(OptimizeStatus::kConverged, "");
      return true;
    }
    return false;
  }

  PoseGraph& graph_;
  const OptimizerConfig& config_;
  OptimizeResult& result_;
  Clock::time_point t0_;
  NormalEquations ne_;
  Evaluation current_;
  double gn_radius_ = kInf;  // LM's fallback: length of the next shortened Gauss-Newton step
};

// Plain Gauss-Newton, as g2o runs it: every step is taken, even one that raises the cost
// (that can be the way out of a poor initial guess); converged when the cost stops changing.
void Run::gauss_newton() {
  for (int it = 0; it < config_.max_iterations; ++it) {
    if (current_.cost == 0.0) return stop(OptimizeStatus::kConverged, "zero cost");
    if (!factorize(0.0)) return;
    const Eigen::VectorXd dx = solve(ne_.b());
    const Snapshot before(graph_);
    ne_.apply(graph_, dx);
    const Evaluation next = linearize();
    if (!std::isfinite(next.cost)) {
      before.restore(graph_);
      current_ = linearize();
      return stop(OptimizeStatus::kNoProgress, "Gauss-Newton step gave a non-finite cost");
    }
    if (accept(next, dx.norm(), 0.0, 0)) return;
  }
  stop(OptimizeStatus::kMaxIterations, "iteration limit reached");
}

// Levenberg-Marquardt with Nielsen's damping update (Madsen, Nielsen, Tingleff 2004, eq. 2.21):
// accepted: lambda *= max(1/3, 1 - (2 rho - 1)^3), nu = 2; rejected: lambda *= nu, nu *= 2.
// Two changes against the textbook make it work on pose graphs (docs/graph.md, "Why LM
// stalled"): lambda starts at 1e-12, below the smallest eigenvalue of the diag(H)-scaled H of
// a long pose chain, and a rejected damped step is followed by a try of the Gauss-Newton
// direction shortened to a trust length (damping suppresses exactly the long-wavelength
// components that carry the correction from an odometry initial guess).
void Run::levenberg_marquardt() {
  double lambda = config_.initial_lambda;
  double nu = 2.0;
  if (config_.lm_damping == LmDamping::kLevenberg) ne_.use_uniform_damping(ne_.max_diagonal());
  for (int it = 0; it < config_.max_iterations; ++it) {
    if (current_.cost == 0.0) return stop(OptimizeStatus::kConverged, "zero cost");
    int rejected = 0;
    while (true) {
      if (lambda > kMaxLambda) return stop(OptimizeStatus::kNoProgress, "damping exhausted");
      const Clock::time_point t = Clock::now();
      const bool ok = ne_.factorize(lambda);
      result_.phases.factorize += seconds_since(t);
      if (!ok) {  // damping too small to make H + lambda D positive definite
        lambda = std::max(lambda * nu, 1e-9);
        nu *= 2.0;
        ++rejected;
        continue;
      }
      const Eigen::VectorXd dx = solve(ne_.b());
      // Model decrease F(x) - L(dx) = 2 b.dx - dx'H dx = b.dx + lambda dx'D dx, as
      // (H + lambda D) dx = b; D is diag(H) clamped, as factorize() damps it.
      const Eigen::VectorXd D = ne_.damping_diagonal();
      const double predicted = ne_.b().dot(dx) + lambda * dx.dot(D.cwiseProduct(dx));
      const double step_norm = dx.norm();
      const bool may_converge = lambda <= kConvergedLambda;
      if (may_converge && step_is_small(step_norm)) {
        return stop(OptimizeStatus::kConverged, "step below tolerance");
      }
      const Snapshot before(graph_);
      ne_.apply(graph_, dx);
      const Evaluation next = linearize();
      const double rho = (current_.cost - next.cost) / predicted;
      if (std::isfinite(next.cost) && predicted > 0.0 && rho > 0.0) {
        const double r = 2.0 * rho - 1.0;
        const double used = lambda;
        lambda *= std::max(1.0 / 3.0, 1.0 - r * r * r);
        nu = 2.0;
        if (accept(next, step_norm, used, rejected, may_converge)) return;
        break;
      }
      before.restore(graph_);
      current_ = linearize();
      ++rejected;
      const double length = std::isfinite(gn_radius_) ? gn_radius_ : 0.5 * step_norm;
      if (short_gauss_newton_step(length, rejected)) {
        if (result_.status == OptimizeStatus::kConverged) return;
        break;
      }
      if (result_.status == OptimizeStatus::kSingular) return;
      lambda *= nu;
      nu *= 2.0;
    }
  }
  stop(OptimizeStatus::kMaxIterations, "iteration limit reached");
}

// LM's fallback: the Gauss-Newton step cut to `length`, its length adapted like a trust
// radius (x2 after a good model fit, /2 after a poor one or a rejection). True when accepted;
// then result_.status is kConverged if the full, uncut step converged.
bool Run::short_gauss_newton_step(double length, int& rejected) {
  if (!factorize(0.0)) return false;
  Eigen::VectorXd h = solve(ne_.b());
  const bool cut = h.norm() > length;
  if (cut) h *= length / h.norm();
  const double step_norm = h.norm();
  const double predicted = 2.0 * ne_.b().dot(h) - h.dot(ne_.hessian_times(h));
  const Snapshot before(graph_);
  ne_.apply(graph_, h);
  const Evaluation next = linearize();
  const double rho = (current_.cost - next.cost) / predicted;
  if (std::isfinite(next.cost) && predicted > 0.0 && rho > 0.0) {
    if (rho > 0.75) {
      gn_radius_ = std::max(std::isfinite(gn_radius_) ? gn_radius_ : 0.0, 2.0 * step_norm);
    } else if (rho < 0.25) {
      gn_radius_ = 0.5 * step_norm;
    }
    accept(next, step_norm, 0.0, rejected, !cut);
    return true;
  }
  gn_radius_ = 0.5 * step_norm;
  before.restore(graph_);
  current_ = linearize();
  ++rejected;
  return false;
}

// Powell's dog-leg (Madsen, Nielsen, Tingleff 2004, section 3.3) on the Gauss-Newton step
// h_gn = H^-1 b and the Cauchy step h_sd = alpha b, alpha = b.b / b'H b.
void Run::dog_leg() {
  double radius = config_.initial_radius;
  for (int it = 0; it < config_.max_iterations; ++it) {
    if (current_.cost == 0.0) return stop(OptimizeStatus::kConverged, "zero cost");
    if (!factorize(0.0)) return;
    const Eigen::VectorXd h_gn = solve(ne_.b());
    const Eigen::VectorXd& g = ne_.b();
    const double gn_norm = h_gn.norm();
    // The model decrease 2 g.h - h'H h needs no product with H for the Gauss-Newton step
    // (H h_gn = g, so it is g.h_gn), and for the others only H g, computed once when the
    // Gauss-Newton step first leaves the trust region: h = s g + t h_gn has
    // h'H h = s^2 g'Hg + 2 s t g.g + t^2 g.h_gn.
    const double g_h_gn = g.dot(h_gn);
    const double g_g = g.squaredNorm();
    double g_H_g = -1.0;  // not yet computed
    double alpha = 0.0;
    int rejected = 0;
    while (true) {
      double s = 0.0;  // h = s g + t h_gn
      double t = 1.0;
      if (gn_norm > radius) {
        if (g_H_g < 0.0) {
          g_H_g = g.dot(ne_.hessian_times(g));
          alpha = g_g / g_H_g;
        }
        const double sd_norm = alpha * std::sqrt(g_g);
        if (sd_norm >= radius) {
          s = radius / std::sqrt(g_g);
          t = 0.0;
        } else {  // h_sd + beta (h_gn - h_sd) with |h| = radius
          const Eigen::VectorXd h_sd = alpha * g;
          const Eigen::VectorXd d = h_gn - h_sd;
          const double a = d.squaredNorm();
          const double b = h_sd.dot(d);
          const double c = h_sd.squaredNorm() - radius * radius;
          const double beta = (-b + std::sqrt(b * b - a * c)) / a;
          s = alpha * (1.0 - beta);
          t = beta;
        }
      }
      const bool gauss_newton_step = s == 0.0 && t == 1.0;
      const Eigen::VectorXd h = gauss_newton_step ? h_gn : Eigen::VectorXd(s * g + t * h_gn);
      const double hHh =
          gauss_newton_step ? g_h_gn : s * s * g_H_g + 2.0 * s * t * g_g + t * t * g_h_gn;
      const double predicted = 2.0 * (s * g_g + t * g_h_gn) - hHh;
      const double step_norm = h.norm();
      if (step_is_small(step_norm)) return stop(OptimizeStatus::kConverged, "step below tolerance");
      const Snapshot before(graph_);
      ne_.apply(graph_, h);
      const Evaluation next = linearize();
      const double rho = (current_.cost - next.cost) / predicted;
      if (std::isfinite(next.cost) && predicted > 0.0 && rho > 0.0) {
        if (rho > 0.75) radius = std::max(radius, 3.0 * step_norm);
        if (rho < 0.25) radius = 0.5 * step_norm;
        if (accept(next, step_norm, radius, rejected)) return;
        break;
      }
      before.restore(graph_);
      current_ = linearize();
      radius = 0.5 * step_norm;
      ++rejected;
      if (radius < kMinRelativeRadius * (ne_.state_norm(graph_) + 1.0)) {
        return stop(OptimizeStatus::kNoProgress, "trust region collapsed");
      }
    }
  }
  stop(OptimizeStatus::kMaxIterations, "iteration limit reached");
}

// Fills the result for graphs that are not solved; false when the solver should run.
bool refuse_if_ill_posed(const PoseGraph& graph, OptimizeResult& result) {
  result.gauge = choose_gauge(graph);
  if (result.gauge.unanchored_components == 0) return false;
  result.initial_chi2 = result.final_chi2 = chi2(graph);
  result.initial_cost = result.final_cost = result.initial_chi2;
  result.status = OptimizeStatus::kDisconnected;
  result.message = "graph has " + std::to_string(result.gauge.components) +
                   " connected components, " + std::to_string(result.gauge.unanchored_components) +
                   " without a fixed vertex: fix one vertex in each or connect them";
  return true;
}

// One optimisation of the graph as configured (no GNC): native or Ceres.
void solve_once(PoseGraph& graph, const OptimizerConfig& config, OptimizeResult& result,
                Clock::time_point t0) {
  if (config.backend == Backend::kCeres) {
    detail::optimize_ceres(graph, config, result);
    return;
  }
  Run run(graph, config, result, t0);
  if (run.nothing_to_optimize()) {
    result.status = OptimizeStatus::kNothingToOptimize;
    result.message = "every vertex is fixed";
  } else {
    run.solve_with(config.solver);
  }
  run.finish();
}

// Calls f(chi2_e, whether the kernel applies to e) for every edge at the current estimate.
template <class F>
void for_each_edge_chi2(const PoseGraph& graph, const RobustKernel& kernel, F&& f) {
  for (const PoseEdge& e : graph.pose_edges()) {
    f(edge_chi2(graph, e), kernel_applies(kernel, is_sequential(e)));
  }
  for (const PosePointEdge& e : graph.pose_point_edges()) f(edge_chi2(graph, e), true);
  for (const PointEdge& e : graph.point_edges()) f(edge_chi2(graph, e), true);
}

// The largest chi2 of an edge the kernel applies to, at the current estimate.
double max_robust_chi2(const PoseGraph& graph, const RobustKernel& kernel) {
  double m = 0.0;
  for_each_edge_chi2(graph, kernel, [&](double c, bool applies) {
    if (applies) m = std::max(m, c);
  });
  return m;
}

// Graduated non-convexity with Geman-McClure (Yang et al., RA-L 2020, "GNC-GM"): least squares
// first, then Geman-McClure with d = mu c2 from mu0 = 2 max chi2_e / c2 down to mu = 1, mu / 1.4
// per stage, each stage a full (IRLS) optimisation started from the previous one. A large mu
// makes the surrogate almost convex (every edge counts), so true loop closures pull the
// estimate in before the kernel tightens; a fixed kernel (DCS, Cauchy) started far from the
// solution instead discards them together with the false ones (docs/graph.md).
constexpr double kGncMuFactor = 1.4;
// Stages before the last need not converge tightly (their surrogate is replaced next): they
// stop at this relative decrease, the last stage (and the least-squares start) at the
// configured tolerance.
constexpr double kGncStageTolerance = 1e-3;
constexpr int kGncStageIterations = 25;
// Least squares that has not converged after this many iterations is no start for the
// continuation (then only the DCS estimate is a candidate, see solve_gnc).
constexpr int kGncStartIterations = 50;
// DCS's phi of its paper, for the second start (see solve_gnc).
constexpr double kGncDcsPhi = 1.0;

void gnc_continuation(PoseGraph& graph, const OptimizerConfig& config, OptimizeResult& result,
                      Clock::time_point t0) {
  OptimizerConfig stage = config;
  stage.robust.type = RobustKernelType::kNone;
  stage.max_iterations = std::min(config.max_iterations, kGncStartIterations);
  OptimizeResult first;
  first.gauge = result.gauge;
  solve_once(graph, stage, first, t0);
  result.initial_chi2 = result.initial_cost = first.initial_chi2;
  const double c2 = config.robust.delta;
  if (first.status != OptimizeStatus::kConverged) {  // no continuation from a failed start
    result = first;
    return;
  }
  double mu = std::max(1.0, 2.0 * max_robust_chi2(graph, config.robust) / c2);
  int iterations = first.iterations;
  std::vector<IterationLog> log = first.log;
  PhaseTimes phases = first.phases;
  int stages = 0;
  while (true) {
    stage.robust = {RobustKernelType::kGemanMcClure, mu * c2, config.robust.odometry_exempt};
    stage.function_tolerance =
        mu <= 1.0 ? config.function_tolerance : std::max(config.function_tolerance, kGncStageTolerance);
    stage.max_iterations =
        mu <= 1.0 ? config.max_iterations : std::min(config.max_iterations, kGncStageIterations);
    OptimizeResult r;
    r.gauge = result.gauge;
    const double offset = seconds_since(t0);
    solve_once(graph, stage, r, Clock::now());
    ++stages;
    for (IterationLog entry : r.log) {
      entry.iteration += iterations;
      entry.seconds += offset;
      log.push_back(entry);
    }
    iterations += r.iterations;
    phases.setup += r.phases.setup;
    phases.linearize += r.phases.linearize;
    phases.factorize += r.phases.factorize;
    phases.solve += r.phases.solve;
    if (mu <= 1.0 || r.status == OptimizeStatus::kSingular) {
      const double initial = result.initial_chi2;
      result = r;
      result.initial_chi2 = result.initial_cost = initial;
      break;
    }
    mu = std::max(1.0, mu / kGncMuFactor);
  }
  result.iterations = iterations;
  result.log = std::move(log);
  result.phases = phases;
  result.gnc_stages = stages;
}

// sum rho(chi2_e) under a kernel at the current estimate.
double robust_cost(const PoseGraph& graph, const RobustKernel& kernel) {
  double sum = 0.0;
  for_each_edge_chi2(graph, kernel, [&](double c, bool applies) {
    sum += applies ? evaluate_kernel(kernel, c).rho : c;
  });
  return sum;
}

// GNC's premise is that least squares over every edge lands near the solution. With many
// false loop closures on an odometry start (Carlone's M3500 + 10 %) least squares does not
// even converge and the continuation ends far off, where DCS from the initial estimate
// succeeds; DCS in turn fails from a poor start (the synthetic grid). So the "gnc" option runs
// both and keeps the estimate with the lower final GNC objective (Geman-McClure, d = c2):
// each is a local minimum of a robust surrogate, compared by one objective.
void solve_gnc(PoseGraph& graph, const OptimizerConfig& config, OptimizeResult& result,
               Clock::time_point t0) {
  PoseGraph dcs_graph = graph;
  OptimizerConfig dcs_config = config;
  dcs_config.robust = {RobustKernelType::kDcs, kGncDcsPhi, config.robust.odometry_exempt};
  OptimizeResult dcs;
  dcs.gauge = result.gauge;
  solve_once(dcs_graph, dcs_config, dcs, Clock::now());

  gnc_continuation(graph, config, result, t0);
  const RobustKernel objective{RobustKernelType::kGemanMcClure, config.robust.delta,
                               config.robust.odometry_exempt};
  const double dcs_cost = robust_cost(dcs_graph, objective);
  result.gnc_cost = robust_cost(graph, objective);
  result.gnc_dcs_cost = dcs_cost;
  result.iterations += dcs.iterations;
  if (dcs.status == OptimizeStatus::kConverged &&
      (result.gnc_stages == 0 || dcs_cost < result.gnc_cost)) {
    graph = dcs_graph;
    result.gnc_kept_dcs = true;
    result.status = dcs.status;
    result.converged = true;
    result.message.clear();
    result.final_chi2 = chi2(graph);
    result.final_cost = dcs_cost;
  }
}

}  // namespace

void OptimizerConfig::validate() const {
  std::string bad;
  auto check = [&](bool ok, const char* what) {
    if (!ok) bad += std::string(bad.empty() ? "" : "; ") + what;
  };
  check(max_iterations >= 1, "max_iterations must be >= 1");
  check(function_tolerance >= 0.0 && function_tolerance < 1.0,
        "function_tolerance must be in [0, 1)");
  check(step_tolerance >= 0.0, "step_tolerance must be >= 0");
  check(initial_lambda > 0.0 && std::isfinite(initial_lambda), "initial_lambda must be > 0");
  check(initial_radius > 0.0 && std::isfinite(initial_radius), "initial_radius must be > 0");
  check(robust.delta > 0.0 && std::isfinite(robust.delta), "robust.delta must be > 0");
  if (!bad.empty()) throw ConfigError("OptimizerConfig: " + bad);
}

const char* to_string(OptimizeStatus status) {
  switch (status) {
    case OptimizeStatus::kConverged:
      return "converged";
    case OptimizeStatus::kMaxIterations:
      return "max_iterations";
    case OptimizeStatus::kNoProgress:
      return "no_progress";
    case OptimizeStatus::kDisconnected:
      return "disconnected";
    case OptimizeStatus::kSingular:
      return "singular";
    case OptimizeStatus::kNothingToOptimize:
      return "nothing_to_optimize";
  }
  return "unknown";
}

OptimizeResult optimize(PoseGraph& graph, const OptimizerConfig& config) {
  const Clock::time_point t0 = Clock::now();
  config.validate();
  validate_graph(graph);
  OptimizeResult result;
  if (refuse_if_ill_posed(graph, result)) {
    result.seconds = seconds_since(t0);
    return result;
  }
  if (config.robust.type == RobustKernelType::kGnc) {
    solve_gnc(graph, config, result, t0);
  } else {
    solve_once(graph, config, result, t0);
  }
  result.seconds = seconds_since(t0);
  return result;
}

SolverType parse_solver(const std::string& name) {
  if (name == "gn") return SolverType::kGaussNewton;
  if (name == "lm") return SolverType::kLevenbergMarquardt;
  if (name == "dogleg") return SolverType::kDogLeg;
  throw std::invalid_argument("unknown solver '" + name + "' (expected gn, lm or dogleg)");
}

Backend parse_backend(const std::string& name) {
  if (name == "native") return Backend::kNative;
  if (name == "ceres") return Backend::kCeres;
  throw std::invalid_argument("unknown backend '" + name + "' (expected native or ceres)");
}

CeresSparseLibrary parse_ceres_sparse_library(const std::string& name) {
  if (name == "suitesparse") return CeresSparseLibrary::kSuiteSparse;
  if (name == "eigen") return CeresSparseLibrary::kEigen;
  if (name == "cxsparse") return CeresSparseLibrary::kCxSparse;
  throw std::invalid_argument("unknown Ceres sparse library '" + name +
                              "' (expected suitesparse, eigen or cxsparse)");
}

}  // namespace rfidslam::graph
