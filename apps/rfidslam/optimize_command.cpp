// `rfidslam optimize IN --out OUT [--solver gn|lm|dogleg] [--backend native|ceres]
// [--robust none|huber|cauchy|dcs|gm|gnc] [--linear]`: reads a g2o / TORO / GTSAM graph, optimises
// it, writes g2o at full precision and prints one JSON object with the outcome.
#include <chrono>
#include <ctime>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "rfidslam/graph/linear_solve.hpp"
#include "rfidslam/graph/optimizer.hpp"
#include "rfidslam/io/graph_io.hpp"

namespace rfidslam::app {
namespace {

struct OptimizeArgs {
  std::string in;
  std::string out;
  std::string solver = "dogleg";
  std::string backend = "native";
  std::string robust = "none";
  double robust_delta = 1.0;
  bool robust_loops_only = false;
  std::string linear_solver = "block";
  int max_iterations = 100;
  std::string lm_damping = "marquardt";
  double initial_lambda = 1e-12;
  double initial_radius = 1e4;
  std::string ceres_sparse = "suitesparse";
  bool linear = false;
  bool log = false;
};

graph::OptimizerConfig make_config(const OptimizeArgs& a) {
  graph::OptimizerConfig c;
  c.solver = graph::parse_solver(a.solver);
  c.backend = graph::parse_backend(a.backend);
  c.linear_solver = a.linear_solver == "cholmod" ? graph::LinearSolverType::kCholmodSupernodal
                    : a.linear_solver == "ldlt"  ? graph::LinearSolverType::kSimplicialLdlt
                                                 : graph::LinearSolverType::kBlockCholesky;
  c.max_iterations = a.max_iterations;
  c.lm_damping = a.lm_damping == "levenberg" ? graph::LmDamping::kLevenberg
                                             : graph::LmDamping::kMarquardt;
  c.initial_lambda = a.initial_lambda;
  c.initial_radius = a.initial_radius;
  c.ceres_sparse = graph::parse_ceres_sparse_library(a.ceres_sparse);
  c.robust = {graph::parse_robust_kernel(a.robust), a.robust_delta, a.robust_loops_only};
  c.validate();
  return c;
}

nlohmann::json iteration_log(const graph::OptimizeResult& r) {
  nlohmann::json log = nlohmann::json::array();
  for (const graph::IterationLog& it : r.log) {
    log.push_back({{"iteration", it.iteration}, {"chi2", it.chi2}, {"cost", it.cost},
                   {"step_norm", it.step_norm}, {"damping", it.damping},
                   {"rejected_steps", it.rejected_steps}, {"seconds", it.seconds}});
  }
  return log;
}

nlohmann::json summary(const graph::PoseGraph& g, const graph::OptimizeResult& r) {
  nlohmann::json j = {{"vertices", g.vertex_count()}, {"edges", g.edge_count()},
                      {"initial_chi2", r.initial_chi2}, {"final_chi2", r.final_chi2},
                      {"iterations", r.iterations}, {"seconds", r.seconds},
                      {"converged", r.converged}, {"status", graph::to_string(r.status)}};
  if (r.initial_cost != r.initial_chi2) {
    j["initial_cost"] = r.initial_cost;
    j["final_cost"] = r.final_cost;
  }
  if (r.gauge.auto_fixed) j["gauge_vertex"] = r.gauge.auto_fixed->value;
  if (r.gnc_stages > 0 || r.gnc_kept_dcs) {
    j["gnc"] = {{"stages", r.gnc_stages}, {"cost", r.gnc_cost}, {"dcs_cost", r.gnc_dcs_cost},
                {"kept", r.gnc_kept_dcs ? "dcs" : "gnc"}};
  }
  j["phases_seconds"] = {{"setup", r.phases.setup}, {"linearize", r.phases.linearize},
                         {"factorize", r.phases.factorize}, {"solve", r.phases.solve}};
  if (!r.message.empty()) j["message"] = r.message;
  return j;
}

// The linear Lu & Milios solve, reported in the same shape.
graph::OptimizeResult solve_linear(graph::PoseGraph& g) {
  const graph::LinearSolveResult l = graph::solve_linear_positions(g);
  graph::OptimizeResult r;
  r.status = l.status;
  r.converged = l.solved;
  r.iterations = l.solved ? 1 : 0;
  r.initial_chi2 = r.initial_cost = l.initial_chi2;
  r.final_chi2 = r.final_cost = l.final_chi2;
  r.gauge = l.gauge;
  r.message = l.message;
  return r;
}

void run_optimize(const OptimizeArgs& args) {
  const auto t0 = std::chrono::steady_clock::now();
  const graph::OptimizerConfig config = make_config(args);
  graph::PoseGraph g = io::read_graph(args.in);
  const double read_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::clock_t cpu0 = std::clock();
  const graph::OptimizeResult r = args.linear ? solve_linear(g) : graph::optimize(g, config);
  const double cpu_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  nlohmann::json j = summary(g, r);
  j["cpu_seconds"] = cpu_s;  // process CPU time of the optimisation alone (robust to load)
  j["read_seconds"] = read_s;
  if (args.log) j["log"] = iteration_log(r);
  const bool solved = r.status != graph::OptimizeStatus::kDisconnected &&
                      r.status != graph::OptimizeStatus::kSingular;
  if (solved) io::write_graph(args.out, g);
  j["total_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << j.dump() << '\n';
  if (!solved) throw std::runtime_error("optimize: " + r.message + " (no output written)");
}

void add_optimize_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("optimize", "Optimise a pose graph (g2o, TORO or GTSAM)");
  auto a = std::make_shared<OptimizeArgs>();
  cmd->add_option("in", a->in, "input graph")->required();
  cmd->add_option("--out", a->out, "output g2o file (full precision)")->required();
  cmd->add_option("--solver", a->solver, "gn, lm or dogleg")
      ->check(CLI::IsMember({"gn", "lm", "dogleg"}));
  cmd->add_option("--backend", a->backend, "native or ceres")
      ->check(CLI::IsMember({"native", "ceres"}));
  cmd->add_option("--robust", a->robust,
                  "robust kernel: none, huber, cauchy, dcs, gm (Geman-McClure) or gnc "
                  "(graduated non-convexity with Geman-McClure)")
      ->check(CLI::IsMember({"none", "huber", "cauchy", "dcs", "gm", "gnc"}));
  cmd->add_option("--robust-delta", a->robust_delta,
                  "kernel width (Huber/Cauchy: on sqrt(chi2); DCS phi, gm d, gnc inlier chi2 "
                  "bound c2: on chi2)");
  cmd->add_flag("--robust-loops-only", a->robust_loops_only,
                "no kernel on odometry edges (ids i -> i+1)");
  cmd->add_option("--linear-solver", a->linear_solver,
                  "block (3x3 block Cholesky), ldlt (Eigen SimplicialLDLT) or cholmod (supernodal)")
      ->check(CLI::IsMember({"block", "ldlt", "cholmod"}));
  cmd->add_option("--max-iterations", a->max_iterations, "iteration limit");
  cmd->add_option("--lm-damping", a->lm_damping, "LM damping: marquardt (diag H) or levenberg (I)")
      ->check(CLI::IsMember({"marquardt", "levenberg"}));
  cmd->add_option("--initial-lambda", a->initial_lambda, "LM initial damping");
  cmd->add_option("--initial-radius", a->initial_radius, "dog-leg initial trust radius");
  cmd->add_option("--ceres-sparse", a->ceres_sparse,
                  "Ceres back end's sparse Cholesky: suitesparse, eigen or cxsparse")
      ->check(CLI::IsMember({"suitesparse", "eigen", "cxsparse"}));
  cmd->add_flag("--linear", a->linear, "linear Lu & Milios: positions only, yaw held");
  cmd->add_flag("--log", a->log, "include the per-iteration log in the JSON");
  cmd->callback([a] { run_optimize(*a); });
}

RFIDSLAM_REGISTER_COMMAND("", add_optimize_command);

}  // namespace
}  // namespace rfidslam::app
