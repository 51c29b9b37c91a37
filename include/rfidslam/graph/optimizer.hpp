// Non-linear least-squares optimisation of a PoseGraph: Gauss-Newton, Levenberg-Marquardt
// (Nielsen's damping schedule) and Powell's dog-leg on sparse normal equations, or the Ceres
// back end. Objective: g2o's chi2 = sum e^T Omega e (see edge_errors.hpp), robustified by an
// optional kernel (robust_kernel.hpp).
//
//   graph::OptimizeResult r = graph::optimize(graph, graph::OptimizerConfig{});
//   if (!r.converged) ... r.status says why; r.log holds one entry per iteration.
//
// The gauge: fixed vertices stay put; if none is fixed, the first pose is held fixed (reported
// in r.gauge). A graph with several connected components not each anchored by a fixed vertex
// is not solved: r.status = kDisconnected and the estimate is left unchanged.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rfidslam/graph/graph_check.hpp"
#include "rfidslam/graph/pose_graph.hpp"
#include "rfidslam/graph/robust_kernel.hpp"

namespace rfidslam::graph {

enum class SolverType { kGaussNewton, kLevenbergMarquardt, kDogLeg };
enum class Backend { kNative, kCeres };
/// Sparse Cholesky of the native back end, all on the same fill-reducing block order
/// (docs/graph.md): Cholesky on 3 x 3 / 2 x 2 blocks (Eigen's SimplicialLDLT when pose and point
/// blocks are mixed), Eigen's scalar SimplicialLDLT, or CHOLMOD's supernodal LLT.
enum class LinearSolverType { kBlockCholesky, kSimplicialLdlt, kCholmodSupernodal };
/// Sparse Cholesky library of the Ceres back end's SPARSE_NORMAL_CHOLESKY (Ceres' default is
/// SuiteSparse, i.e. CHOLMOD with its own AMD ordering).
enum class CeresSparseLibrary { kSuiteSparse, kEigen, kCxSparse };
/// LM's damping matrix D in (H + lambda D): Marquardt's diag(H), or Levenberg's c I with
/// c = the largest diagonal entry of the first H (so lambda stays unit-free).
enum class LmDamping { kMarquardt, kLevenberg };

/// Options of optimize(). Defaults suit g2o benchmark graphs; every solver reaches g2o's chi2
/// on every shared file (docs/graph.md). Dog-leg is the default: no extra factorisation when a
/// step is rejected.
struct OptimizerConfig {
  SolverType solver = SolverType::kDogLeg;
  Backend backend = Backend::kNative;
  LinearSolverType linear_solver = LinearSolverType::kBlockCholesky;
  int max_iterations = 100;          ///< Linearisations (accepted or not)
  double function_tolerance = 1e-7;  ///< Stop when (F_old - F_new) / F_old < this
  double step_tolerance = 1e-9;      ///< Stop when |dx| < this * (|x| + this)
  double initial_lambda = 1e-12;     ///< LM damping lambda (relative, see LmDamping)
  LmDamping lm_damping = LmDamping::kMarquardt;
  double initial_radius = 1e4;       ///< Dog-leg trust radius, in the units of x
  RobustKernel robust;               ///< Kernel applied to every edge (see robust_kernel.hpp)
  CeresSparseLibrary ceres_sparse = CeresSparseLibrary::kSuiteSparse;  ///< Ceres back end only

  /// Throws ConfigError naming each bad field.
  void validate() const;
};

/// Why the optimiser stopped.
enum class OptimizeStatus {
  kConverged,         ///< Relative cost decrease or step below tolerance
  kMaxIterations,     ///< Iteration limit reached first
  kNoProgress,        ///< No step could decrease the cost (damping or radius exhausted)
  kDisconnected,      ///< Components without a fixed vertex: not solved
  kSingular,          ///< The normal equations are singular (under-constrained vertices)
  kNothingToOptimize  ///< Every vertex is fixed
};
const char* to_string(OptimizeStatus status);

/// One iteration: the state after it.
struct IterationLog {
  int iteration = 0;
  double chi2 = 0.0;        ///< sum e^T Omega e after the iteration
  double cost = 0.0;        ///< robustified objective after the iteration
  double step_norm = 0.0;   ///< |dx| of the last tried step
  double damping = 0.0;     ///< LM lambda or dog-leg radius used (0 for GN)
  int rejected_steps = 0;   ///< Steps tried and rejected within this iteration
  double seconds = 0.0;     ///< Since the start of optimize()
};

/// Where the time went [s] (native back end; Ceres reports only the total).
struct PhaseTimes {
  double setup = 0.0;      ///< Checks, block ordering, sparsity pattern
  double linearize = 0.0;  ///< Errors, Jacobians, filling H and b
  double factorize = 0.0;  ///< Numeric (and the one symbolic) factorisation
  double solve = 0.0;      ///< Triangular solves and step bookkeeping
};

struct OptimizeResult {
  OptimizeStatus status = OptimizeStatus::kMaxIterations;
  bool converged = false;
  int iterations = 0;
  double initial_chi2 = 0.0;
  double final_chi2 = 0.0;
  double initial_cost = 0.0;  ///< Robustified objective (equals chi2 without a kernel)
  double final_cost = 0.0;
  double seconds = 0.0;
  Gauge gauge;
  PhaseTimes phases;
  // Robust kGnc only (robust_kernel.hpp, docs/graph.md): the continuation's Geman-McClure
  // stages after its least-squares start, its final objective (Geman-McClure, d = c2), the same
  // objective at the DCS estimate run beside it, and whether that estimate was kept (lower).
  int gnc_stages = 0;
  double gnc_cost = 0.0;
  double gnc_dcs_cost = 0.0;
  bool gnc_kept_dcs = false;
  std::vector<IterationLog> log;
  std::string message;  ///< Human-readable reason when not converged
};

/// Optimises the graph's estimate in place. Throws std::invalid_argument for invalid graphs
/// (validate_graph) and ConfigError for an invalid config; returns every other outcome.
OptimizeResult optimize(PoseGraph& graph, const OptimizerConfig& config = {});

/// Parses "gn", "lm", "dogleg" and "native", "ceres"; throws std::invalid_argument.
SolverType parse_solver(const std::string& name);
Backend parse_backend(const std::string& name);
/// Parses "suitesparse", "eigen", "cxsparse"; throws std::invalid_argument.
CeresSparseLibrary parse_ceres_sparse_library(const std::string& name);

}  // namespace rfidslam::graph
