// Scale of the fingerprint pipeline: synthetic warehouse runs of 10^3 .. 10^6 inquiries in
// worlds of 10^2 .. 10^5 tags (tags = inquiries / 10, constant tag density), inverted-index
// candidates and a bounded training sample; and the candidates' recall against the paper's
// exhaustive search where that is affordable. Counters: per-step seconds, loop closures,
// peak resident memory.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "rfidslam/eval/ate.hpp"
#include "rfidslam/fingerprints/pipeline.hpp"
#include "rfidslam/fingerprints/reduced_graph.hpp"
#include "rfidslam/fingerprints/synthetic.hpp"

namespace rfidslam::fingerprints {
namespace {

/// A warehouse with tags = inquiries / 10 at the density of the default synthetic world.
SyntheticConfig warehouse(std::size_t inquiries) {
  SyntheticConfig c;
  c.inquiries = inquiries;
  c.tags = std::max<std::size_t>(100, inquiries / 10);
  // The default world has 400 tags along 3 aisles of 12 m: keep tags per aisle metre.
  const double s = std::sqrt(double(c.tags) / 400.0);
  c.aisles = std::max(2, int(std::lround(3.0 * s)));
  c.aisle_length_m = double(c.tags) / 400.0 * 36.0 / double(c.aisles);
  return c;
}

/// Mean position error per inquiry after rigid alignment to the truth [m].
double mean_error_m(const std::vector<Pose2>& poses, const Run& run) {
  std::vector<eval::PosePair> pairs;
  pairs.reserve(poses.size());
  for (std::size_t k = 0; k < poses.size(); ++k) {
    pairs.push_back({run.truth[k].t_s, poses[k], run.truth[k].pose});
  }
  return eval::absolute_trajectory_error(pairs).position_m.mean;
}

/// Loop closures whose two nodes lie more than 1 m apart in truth (the experiments' rule).
double false_loops(const FingerprintSlamResult& r, const Run& run) {
  std::size_t n = 0;
  for (const LoopClosure& l : r.loop_closures) {
    n += (run.truth[l.candidate.i].pose.translation() -
          run.truth[l.candidate.j].pose.translation()).norm() > 1.0;
  }
  return double(n);
}

double peak_rss_gib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / (1024.0 * 1024.0);  // ru_maxrss is in KiB on Linux
}

void BM_PipelineScale(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Run run = synthetic_uhf_run(warehouse(n));
  const FingerprintConfig config = scale_config();
  FingerprintSlamResult r;
  std::size_t pairs = 0;
  std::size_t postings = 0;
  for (auto _ : state) {
    const PreparedRun prepared = prepare_run(run, config);
    pairs = prepared.pairs_classified;
    for (const Fingerprint& f : prepared.combined) {
      for (const SparseCounts& a : f.antennas) postings += a.size();
    }
    r = estimate(prepared, config);
    benchmark::DoNotOptimize(r.estimate.data());
  }
  state.counters["tags"] = double(run.tag_truth.size());
  state.counters["loops"] = double(r.loop_closures.size());
  state.counters["false_loops"] = false_loops(r, run);
  state.counters["rejected_loops"] = double(r.rejected_loop_closures.size());
  state.counters["candidates"] = double(r.candidates.size());
  state.counters["pairs_classified"] = double(pairs);
  state.counters["entries_per_fp"] = double(postings) / double(r.estimate.size());
  state.counters["graph_vertices"] = double(r.graph.poses().size());
  state.counters["graph_places"] = double(r.graph_places);
  state.counters["iterations"] = double(r.optimization.iterations);
  state.counters["error_m"] = mean_error_m(r.estimate, run);
  state.counters["odometry_error_m"] = mean_error_m(r.odometry, run);
  // CPU seconds of all threads per step (on a shared, loaded machine wall time mostly measures
  // the other processes); wall seconds of the whole pipeline in wall_s.
  state.counters["wall_s"] = r.times.total();
  state.counters["cpu_s"] = r.cpu_times.total();
  state.counters["fingerprints_cpu_s"] = r.cpu_times.fingerprints_s;
  state.counters["training_cpu_s"] = r.cpu_times.training_s;
  state.counters["model_cpu_s"] = r.cpu_times.model_s;
  state.counters["candidates_cpu_s"] = r.cpu_times.candidates_s;
  state.counters["classify_cpu_s"] = r.cpu_times.classify_s;
  state.counters["optimize_cpu_s"] = r.cpu_times.optimize_s;
  state.counters["fingerprints_wall_s"] = r.times.fingerprints_s;
  state.counters["training_wall_s"] = r.times.training_s + r.times.model_s;
  state.counters["candidates_wall_s"] = r.times.candidates_s;
  state.counters["classify_wall_s"] = r.times.classify_s;
  state.counters["screen_wall_s"] = r.times.screen_s;
  state.counters["optimize_wall_s"] = r.times.optimize_s;
  state.counters["peak_rss_GiB"] = peak_rss_gib();
}
BENCHMARK(BM_PipelineScale)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

/// The keyframe graph against the full one (a vertex per inquiry) on the same prepared run:
/// mean error and optimisation CPU seconds of each (the same-run ratio).
void BM_KeyframeVsFullGraph(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Run run = synthetic_uhf_run(warehouse(n));
  const FingerprintConfig keyed = scale_config();
  FingerprintConfig full = keyed;
  full.graph_keyframe_spacing_m = 0.0;
  full.graph_reduced = false;
  for (auto _ : state) {
    const PreparedRun prepared = prepare_run(run, keyed);
    const FingerprintSlamResult k = estimate(prepared, keyed);
    const FingerprintSlamResult f = estimate(prepared, full);
    state.counters["loops"] = double(k.loop_closures.size());
    state.counters["keyframe_vertices"] = double(k.graph.poses().size());
    state.counters["keyframe_error_m"] = mean_error_m(k.estimate, run);
    state.counters["full_error_m"] = mean_error_m(f.estimate, run);
    state.counters["odometry_error_m"] = mean_error_m(f.odometry, run);
    state.counters["keyframe_optimize_cpu_s"] = k.cpu_times.optimize_s - prepared.cpu_times.optimize_s;
    state.counters["full_optimize_cpu_s"] = f.cpu_times.optimize_s - prepared.cpu_times.optimize_s;
  }
}
BENCHMARK(BM_KeyframeVsFullGraph)
    ->Arg(10000)
    ->Arg(100000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

/// Flops of a Cholesky factorisation of the graph's vertex adjacency (one scalar per vertex;
/// a 3 x 3 block solver does ~27 times as many) in Eigen's AMD order: sum over the factor's
/// columns of their squared non-zero counts. A measure of the fill that, unlike a timing, does
/// not depend on the machine's load.
double factor_flops(const graph::PoseGraph& g) {
  std::unordered_map<std::int64_t, int> index;
  for (const graph::PoseVertex& v : g.poses()) index.emplace(v.id.value, int(index.size()));
  const int n = int(index.size());
  std::vector<Eigen::Triplet<double>> entries;
  std::vector<double> degree(std::size_t(n), 1.0);
  for (const graph::PoseEdge& e : g.pose_edges()) {
    const int a = index.at(e.from.value);
    const int b = index.at(e.to.value);
    entries.emplace_back(std::max(a, b), std::min(a, b), -1e-3);
    degree[std::size_t(a)] += 1.0;
    degree[std::size_t(b)] += 1.0;
  }
  for (int k = 0; k < n; ++k) entries.emplace_back(k, k, degree[std::size_t(k)]);
  Eigen::SparseMatrix<double> m(n, n);
  m.setFromTriplets(entries.begin(), entries.end());
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> llt(m);
  const Eigen::SparseMatrix<double> l = llt.matrixL();
  double flops = 0.0;
  for (int k = 0; k < n; ++k) {
    const double c = double(l.outerIndexPtr()[k + 1] - l.outerIndexPtr()[k]);
    flops += c * c;
  }
  return flops;
}

/// Settings of the graph and the gate on the same run (keyframe spacing in m / the
/// optimiser's function tolerance exponent / index_min_score x 10; the first row is session 5's
/// scale setting, the last this session's scale_config()): loops, false loops, pairs classified,
/// mean error, final chi2, iterations, optimisation CPU, the native back end's factorisation
/// seconds and factor_flops. The run is prepared again only when the gate changes.
void BM_KeyframeGraphOptions(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Run run = synthetic_uhf_run(warehouse(n));
  struct Setting {
    double spacing_m;
    int tolerance_exp;
    double gate;
  };
  const std::vector<Setting> settings = {{5.0, -7, 1.5},  {10.0, -7, 1.5}, {5.0, -4, 1.5},
                                         {5.0, -7, 2.5},  {10.0, -4, 2.5}};
  for (auto _ : state) {
    std::optional<double> prepared_for;
    PreparedRun prepared;
    for (const Setting& s : settings) {
      FingerprintConfig c = scale_config();
      c.graph_reduced = false;  // session 6's keyframe graph (BM_ReducedGraph compares)
      c.index_min_score = s.gate;
      if (prepared_for != s.gate) {
        prepared = prepare_run(run, c);
        prepared_for = s.gate;
      }
      c.graph_keyframe_spacing_m = s.spacing_m;
      c.optimizer.function_tolerance = std::pow(10.0, s.tolerance_exp);
      const FingerprintSlamResult r = estimate(prepared, c);
      const std::string tag = "_" + std::to_string(int(s.spacing_m)) + "_" +
                              std::to_string(-s.tolerance_exp) + "_" +
                              std::to_string(int(std::lround(10 * s.gate)));
      state.counters["loops" + tag] = double(r.loop_closures.size());
      state.counters["false" + tag] = false_loops(r, run);
      state.counters["pairs" + tag] = double(prepared.pairs_classified);
      state.counters["error_m" + tag] = mean_error_m(r.estimate, run);
      state.counters["chi2" + tag] = r.optimization.final_chi2;
      state.counters["iterations" + tag] = double(r.optimization.iterations);
      state.counters["optimize_cpu_s" + tag] = r.cpu_times.optimize_s - prepared.cpu_times.optimize_s;
      state.counters["factorize_s" + tag] = r.optimization.phases.factorize;
      state.counters["factor_flops" + tag] = factor_flops(r.graph);
      state.counters["candidates_cpu_s" + tag] = prepared.cpu_times.candidates_s;
      state.counters["classify_cpu_s" + tag] = prepared.cpu_times.classify_s;
    }
  }
}
BENCHMARK(BM_KeyframeGraphOptions)
    ->Arg(10000)
    ->Arg(100000)
    ->Arg(300000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

/// The reduced pose graph against the keyframe graph on the same prepared run, by relaxation
/// sweeps (0 to 200) and polishing dog-leg iterations on the keyframe graph after them
/// ("polish"; "full": every keyframe a vertex): loops, false loops (> 1 m apart in
/// truth), loops rejected by chi2, vertices solved, mean error, optimisation CPU seconds and
/// factor_flops of the graph solved.
void BM_ReducedGraph(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Run run = synthetic_uhf_run(warehouse(n));
  struct Setting {
    std::string name;
    bool reduced;
    std::size_t sweeps;
    int polish;
  };
  const std::vector<Setting> settings = {
      {"full", false, 0, 0},        {"reduced0", true, 0, 0},    {"reduced50", true, 50, 0},
      {"reduced200", true, 200, 0}, {"polish1", true, 50, 1},    {"polish2", true, 50, 2}};
  for (auto _ : state) {
    const PreparedRun prepared = prepare_run(run, scale_config());
    for (const Setting& s : settings) {
      FingerprintConfig c = scale_config();
      c.graph_reduced = s.reduced;
      c.graph_relax_sweeps = s.sweeps;
      c.graph_polish_iterations = s.polish;
      const FingerprintSlamResult r = estimate(prepared, c);
      graph::PoseGraph solved = r.graph;
      if (s.reduced && !r.loop_closures.empty()) {
        solved = build_reduced_graph(r.graph, assign_places(r.graph, r.loop_closures.size()));
      }
      const std::string tag = "_" + s.name;
      state.counters["loops" + tag] = double(r.loop_closures.size());
      state.counters["false" + tag] = false_loops(r, run);
      state.counters["rejected" + tag] = double(r.rejected_loop_closures.size());
      state.counters["vertices" + tag] = double(r.graph_places);
      state.counters["error_m" + tag] = mean_error_m(r.estimate, run);
      state.counters["optimize_cpu_s" + tag] = r.cpu_times.optimize_s - prepared.cpu_times.optimize_s;
      state.counters["factor_flops" + tag] = factor_flops(solved);
    }
  }
}
BENCHMARK(BM_ReducedGraph)
    ->Arg(10000)
    ->Arg(100000)
    ->Arg(300000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

/// The native back end's sparse Cholesky for the scale setting's optimisation (reduced solve
/// and polish) on the same prepared run: block Cholesky (the default), CHOLMOD supernodal
/// (dense fronts through BLAS) and Eigen's scalar LDLT, all on the same block order. Loops,
/// rejected loops, mean error and the optimisation step's CPU and wall seconds.
void BM_LinearSolver(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Run run = synthetic_uhf_run(warehouse(n));
  const std::vector<std::pair<std::string, graph::LinearSolverType>> solvers = {
      {"block", graph::LinearSolverType::kBlockCholesky},
      {"cholmod", graph::LinearSolverType::kCholmodSupernodal},
      {"ldlt", graph::LinearSolverType::kSimplicialLdlt}};
  for (auto _ : state) {
    const PreparedRun prepared = prepare_run(run, scale_config());
    for (const auto& [name, type] : solvers) {
      FingerprintConfig c = scale_config();
      c.optimizer.linear_solver = type;
      const FingerprintSlamResult r = estimate(prepared, c);
      const std::string tag = "_" + name;
      state.counters["loops" + tag] = double(r.loop_closures.size());
      state.counters["rejected" + tag] = double(r.rejected_loop_closures.size());
      state.counters["error_m" + tag] = mean_error_m(r.estimate, run);
      state.counters["optimize_cpu_s" + tag] = r.cpu_times.optimize_s - prepared.cpu_times.optimize_s;
      state.counters["optimize_wall_s" + tag] = r.times.optimize_s - prepared.times.optimize_s;
    }
  }
}
BENCHMARK(BM_LinearSolver)
    ->Arg(100000)
    ->Arg(1000000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

/// True if the candidate pairs the same places as the loop closure: both nodes within 4
/// inquiries (1 m at 0.25 m spacing, one screening window).
bool near_pair(const LoopCandidate& c, const LoopCandidate& l) {
  const auto near = [](std::size_t a, std::size_t b) { return std::abs(double(a) - double(b)) <= 4.0; };
  return near(c.i, l.i) && near(c.j, l.j);
}

/// Share of `reference` matched by some candidate of `found` (near_pair).
double share_found(const std::vector<LoopClosure>& reference, const std::vector<LoopCandidate>& found) {
  if (reference.empty()) return 1.0;
  std::size_t hits = 0;
  for (const LoopClosure& l : reference) {
    hits += std::any_of(found.begin(), found.end(),
                        [&](const LoopCandidate& c) { return near_pair(c, l.candidate); });
  }
  return double(hits) / double(reference.size());
}

/// Recall of the inverted index against the paper's exhaustive search on one run, per index
/// setting (partners per query / postings per (tag, antenna) / visit window in dm / gate on
/// the summed cosine x 10 / stride / coarse stride / min weight x 100):
/// - recall: share of the exhaustive candidates (p >= theta_p, before screening) also proposed;
/// - loop_recall: share of the exhaustive screened loop closures with an index candidate near
///   both nodes (near_pair);
/// - screened_recall: the same against the index's own screened loop closures (what enters
///   the graph);
/// - search_cpu_s: CPU seconds of candidate search + classification (exhaustive in
///   exhaustive_search_cpu_s: the same-run ratio).
void BM_IndexRecallVsExhaustive(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Run run = synthetic_uhf_run(warehouse(n));
  FingerprintConfig exhaustive = scale_config();
  exhaustive.search = CandidateSearch::kExhaustive;
  struct Setting {
    std::size_t partners;
    std::size_t cap;
    double window_m;
    double gate;
    std::size_t stride;
    std::size_t coarse;
    double min_weight;
  };
  // Session 3's rows (docs/benchmarks.md), the coarse-to-fine ones of session 4 and the
  // faint-entry ones of session 5 (min weight 0.05, 0.1, 0.15), gates 2.0 and 2.5 (session 6).
  const std::vector<Setting> settings = {
      {4, 1024, 2.0, 0.0, 1, 1, 0.0}, {4, 512, 2.0, 0.0, 1, 2, 0.0},  {4, 1024, 2.0, 0.0, 1, 4, 0.0},
      {4, 1024, 2.0, 0.0, 2, 1, 0.0}, {4, 512, 2.0, 0.0, 1, 2, 0.05}, {4, 512, 2.0, 0.0, 1, 2, 0.1},
      {4, 512, 2.0, 0.0, 1, 2, 0.15}, {4, 512, 2.0, 1.5, 1, 2, 0.1}, {4, 512, 2.0, 2.0, 1, 2, 0.1},
      {4, 512, 2.0, 2.5, 1, 2, 0.1}};
  for (auto _ : state) {
    const FingerprintSlamResult e = run_fingerprint_slam(run, exhaustive);
    state.counters["exhaustive_candidates"] = double(e.candidates.size());
    state.counters["exhaustive_loops"] = double(e.loop_closures.size());
    state.counters["exhaustive_search_cpu_s"] = e.cpu_times.candidates_s + e.cpu_times.classify_s;
    for (const Setting& s : settings) {
      FingerprintConfig indexed = scale_config();
      indexed.index_candidates_per_query = s.partners;
      indexed.index_max_posting = s.cap;
      indexed.index_visit_window_m = s.window_m;
      indexed.index_min_score = s.gate;
      indexed.index_stride = s.stride;
      indexed.index_coarse_stride = s.coarse;
      indexed.index_min_weight = s.min_weight;
      const PreparedRun prepared = prepare_run(run, indexed);
      const FingerprintSlamResult x = estimate(prepared, indexed);
      const std::set<LoopCandidate> found(x.candidates.begin(), x.candidates.end());
      std::size_t hits = 0;
      for (const LoopCandidate& c : e.candidates) hits += found.count(c);
      std::vector<LoopCandidate> screened;
      for (const LoopClosure& l : x.loop_closures) screened.push_back(l.candidate);
      const std::string tag = "_" + std::to_string(s.partners) + "_" + std::to_string(s.cap) +
                              "_" + std::to_string(int(std::lround(10 * s.window_m))) +
                              "_" + std::to_string(int(std::lround(10 * s.gate))) + "_" +
                              std::to_string(s.stride) + "_" + std::to_string(s.coarse) + "_" +
                              std::to_string(int(std::lround(100 * s.min_weight)));
      state.counters["pairs_per_query" + tag] =
          double(prepared.pairs_classified) / double(prepared.combined.size());
      state.counters["recall" + tag] =
          e.candidates.empty() ? 1.0 : double(hits) / double(e.candidates.size());
      state.counters["loop_recall" + tag] = share_found(e.loop_closures, x.candidates);
      state.counters["screened_recall" + tag] = share_found(e.loop_closures, screened);
      state.counters["loops" + tag] = double(x.loop_closures.size());
      state.counters["search_cpu_s" + tag] = x.cpu_times.candidates_s + x.cpu_times.classify_s;
    }
  }
}
BENCHMARK(BM_IndexRecallVsExhaustive)
    ->Arg(3000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
}  // namespace rfidslam::fingerprints

BENCHMARK_MAIN();
