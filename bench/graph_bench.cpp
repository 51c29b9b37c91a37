// Graph back end benchmarks: sparse factorisations (Eigen SimplicialLDLT vs CHOLMOD), native vs
// Ceres on the shared pose graphs, and growth on synthetic grid worlds and tag grids.
//   build/graph/bench/graph_bench --benchmark_filter=Factorize
// Dataset benchmarks are skipped when ../shared is absent. Counters: chi2, iterations, and
// peak_rss_MiB (process-wide peak: run one size per process for memory figures).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <filesystem>
#include <random>
#include <utility>

#include "../src/graph/normal_equations.hpp"
#include "rfidslam/graph/linear_solve.hpp"
#include "rfidslam/graph/optimizer.hpp"
#include "rfidslam/graph/synthetic.hpp"
#include "rfidslam/io/graph_io.hpp"

namespace {

using namespace rfidslam;

const char* const kFiles[] = {
    "sesync_intel.g2o",          "derived/sesync_manhattan_odominit.g2o",
    "sesync_city10000.g2o",      "derived/sesync_CSAIL_odominit.g2o",
    "sesync_ais2klinik.g2o",     "carlone_input_M3500_g2o.g2o",
    "carlone_input_INTEL_g2o.g2o", "derived/carlone_FR079_P_toro.g2o"};

std::filesystem::path dataset(const char* name) {
  return std::filesystem::path(RFIDSLAM_SHARED_DIR) / "datasets" / "posegraph" / name;
}

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

void report(benchmark::State& state, const graph::OptimizeResult& r) {
  state.counters["chi2"] = r.final_chi2;
  state.counters["iterations"] = r.iterations;
  state.counters["converged"] = r.converged ? 1 : 0;
  state.counters["linearize_s"] = r.phases.linearize;
  state.counters["factorize_s"] = r.phases.factorize;
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

// Numeric factorisation of city10000's Hessian at its initial guess (symbolic done once).
void BM_Factorize(benchmark::State& state, graph::LinearSolverType type) {
  const auto path = dataset("sesync_city10000.g2o");
  if (!std::filesystem::exists(path)) return state.SkipWithError("dataset absent");
  const graph::PoseGraph g = io::read_graph(path);
  graph::detail::NormalEquations ne(g, graph::choose_gauge(g), false, {}, type);
  ne.linearize(g);
  ne.factorize();
  for (auto _ : state) benchmark::DoNotOptimize(ne.factorize());
  state.counters["dimension"] = ne.dimension();
}
BENCHMARK_CAPTURE(BM_Factorize, ldlt, graph::LinearSolverType::kSimplicialLdlt)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Factorize, cholmod, graph::LinearSolverType::kCholmodSupernodal)
    ->Unit(benchmark::kMillisecond);

// One linearisation (errors, Jacobians, in-place fill of H and b) of city10000.
void BM_Linearize(benchmark::State& state) {
  const auto path = dataset("sesync_city10000.g2o");
  if (!std::filesystem::exists(path)) return state.SkipWithError("dataset absent");
  const graph::PoseGraph g = io::read_graph(path);
  graph::detail::NormalEquations ne(g, graph::choose_gauge(g), false, {},
                                    graph::LinearSolverType::kSimplicialLdlt);
  for (auto _ : state) benchmark::DoNotOptimize(ne.linearize(g));
}
BENCHMARK(BM_Linearize)->Unit(benchmark::kMillisecond);

// Optimisation from the file's initial guess; parsing excluded (see the CLI timings for that).
void BM_Dataset(benchmark::State& state, graph::Backend backend, graph::SolverType solver) {
  const char* name = kFiles[state.range(0)];
  const auto path = dataset(name);
  if (!std::filesystem::exists(path)) return state.SkipWithError("dataset absent");
  const graph::PoseGraph original = io::read_graph(path);
  graph::OptimizeResult r;
  for (auto _ : state) {
    state.PauseTiming();
    graph::PoseGraph g = original;
    state.ResumeTiming();
    r = graph::optimize(g, {.solver = solver, .backend = backend});
  }
  state.SetLabel(name);
  report(state, r);
}
BENCHMARK_CAPTURE(BM_Dataset, native_gn, graph::Backend::kNative, graph::SolverType::kGaussNewton)
    ->DenseRange(0, 7)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Dataset, native_lm, graph::Backend::kNative,
                  graph::SolverType::kLevenbergMarquardt)
    ->DenseRange(0, 7)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Dataset, native_dogleg, graph::Backend::kNative, graph::SolverType::kDogLeg)
    ->DenseRange(0, 7)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Dataset, ceres_lm, graph::Backend::kCeres,
                  graph::SolverType::kLevenbergMarquardt)
    ->DenseRange(0, 7)->Unit(benchmark::kMillisecond);

// Times solve(copy of graph) per iteration, the copy untimed; returns the last result.
template <typename Solve>
auto time_on_copies(benchmark::State& state, const graph::PoseGraph& graph, Solve solve) {
  decltype(solve(std::declval<graph::PoseGraph&>())) r{};
  for (auto _ : state) {
    state.PauseTiming();
    graph::PoseGraph g = graph;
    state.ResumeTiming();
    r = solve(g);
  }
  return r;
}

graph::SyntheticGraph grid_world(const benchmark::State& state) {
  std::mt19937_64 rng(1);
  return graph::make_grid_world({.poses = static_cast<std::size_t>(state.range(0))}, rng);
}

// Gauss-Newton on a grid world of state.range(0) poses from dead reckoning, native or Ceres
// (Ceres: LM with a 1e12 initial trust radius, its nearest to GN).
void BM_GridWorld(benchmark::State& state, graph::Backend backend) {
  const graph::SyntheticGraph s = grid_world(state);
  const graph::OptimizeResult r = time_on_copies(state, s.graph, [&](graph::PoseGraph& g) {
    return graph::optimize(g, {.solver = graph::SolverType::kGaussNewton, .backend = backend});
  });
  state.counters["edges"] = static_cast<double>(s.graph.edge_count());
  report(state, r);
}
BENCHMARK_CAPTURE(BM_GridWorld, GaussNewton, graph::Backend::kNative)
    ->RangeMultiplier(10)->Range(1000, 1000000)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GridWorld, Ceres, graph::Backend::kCeres)
    ->RangeMultiplier(10)->Range(1000, 1000000)->Iterations(1)->Unit(benchmark::kMillisecond);

graph::LinearSolveResult solve_linear(graph::PoseGraph& g) { return graph::solve_linear_positions(g); }

void report_linear(benchmark::State& state, const graph::LinearSolveResult& r) {
  state.counters["chi2"] = r.final_chi2;
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

// Linear Lu & Milios (positions with yaw held) on the same grid worlds.
void BM_GridWorldLinear(benchmark::State& state) {
  report_linear(state, time_on_copies(state, grid_world(state).graph, solve_linear));
}
BENCHMARK(BM_GridWorldLinear)
    ->RangeMultiplier(10)->Range(1000, 1000000)->Iterations(1)->Unit(benchmark::kMillisecond);

// Linear Lu & Milios on a tag grid of state.range(0) tags.
void BM_LinearTags(benchmark::State& state) {
  std::mt19937_64 rng(2);
  const graph::SyntheticGraph s =
      graph::make_tag_grid({.tags = static_cast<std::size_t>(state.range(0))}, rng);
  report_linear(state, time_on_copies(state, s.graph, solve_linear));
}
BENCHMARK(BM_LinearTags)
    ->RangeMultiplier(10)->Range(100, 1000000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
