// Scale of the fingerprint pipeline: synthetic warehouse runs of 10^3 .. 10^6 inquiries in
// worlds of 10^2 .. 10^5 tags (tags = inquiries / 10, constant tag density), inverted-index
// candidates and a bounded training sample; and the candidates' recall against the paper's
// exhaustive search where that is affordable. Counters: per-step seconds, loop closures,
// peak resident memory.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "rfidslam/fingerprints/pipeline.hpp"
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

/// The configuration used at scale: inverted index, bounded training sample.
FingerprintConfig scalable() {
  FingerprintConfig c;
  c.search = CandidateSearch::kInvertedIndex;
  c.max_training_samples = 50000;
  c.index_candidates_per_query = 4;
  c.index_max_posting = 32;
  return c;
}

double peak_rss_gib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / (1024.0 * 1024.0);  // ru_maxrss is in KiB on Linux
}

void BM_PipelineScale(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Run run = synthetic_uhf_run(warehouse(n));
  const FingerprintConfig config = scalable();
  FingerprintSlamResult r;
  for (auto _ : state) {
    r = run_fingerprint_slam(run, config);
    benchmark::DoNotOptimize(r.estimate.data());
  }
  state.counters["tags"] = double(run.tag_truth.size());
  state.counters["loops"] = double(r.loop_closures.size());
  state.counters["pairs"] = double(r.candidates.size());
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
  state.counters["peak_rss_GiB"] = peak_rss_gib();
}
BENCHMARK(BM_PipelineScale)
    ->RangeMultiplier(10)
    ->Range(1000, 1000000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

/// Share of the exhaustive search's candidates (p >= theta_p, before screening) that the
/// inverted index also proposes, and both searches' times.
void BM_IndexRecallVsExhaustive(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Run run = synthetic_uhf_run(warehouse(n));
  FingerprintConfig exhaustive = scalable();
  exhaustive.search = CandidateSearch::kExhaustive;
  const FingerprintConfig indexed = scalable();
  double recall = 0.0;
  double exhaustive_s = 0.0;
  double indexed_s = 0.0;
  std::size_t reference = 0;
  for (auto _ : state) {
    const FingerprintSlamResult e = run_fingerprint_slam(run, exhaustive);
    const FingerprintSlamResult x = run_fingerprint_slam(run, indexed);
    exhaustive_s = e.times.candidates_s + e.times.classify_s;
    indexed_s = x.times.candidates_s + x.times.classify_s;
    const std::set<LoopCandidate> found(x.candidates.begin(), x.candidates.end());
    std::size_t hits = 0;
    for (const LoopCandidate& c : e.candidates) hits += found.count(c);
    reference = e.candidates.size();
    recall = reference == 0 ? 1.0 : double(hits) / double(reference);
  }
  state.counters["recall"] = recall;
  state.counters["exhaustive_candidates"] = double(reference);
  state.counters["exhaustive_search_s"] = exhaustive_s;
  state.counters["index_search_s"] = indexed_s;
}
BENCHMARK(BM_IndexRecallVsExhaustive)
    ->Arg(1000)
    ->Arg(3000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
}  // namespace rfidslam::fingerprints

BENCHMARK_MAIN();
