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
#include <string>
#include <vector>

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
/// setting (partners per query / postings per (tag, antenna) / visit window in dm):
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
  FingerprintConfig exhaustive = scalable();
  exhaustive.search = CandidateSearch::kExhaustive;
  struct Setting {
    std::size_t partners;
    std::size_t cap;
    double window_m;
  };
  const std::vector<Setting> settings = {{1, 256, 2.0}, {2, 256, 2.0}, {4, 256, 2.0},
                                         {8, 256, 2.0}, {16, 256, 2.0}, {4, 32, 2.0},
                                         {4, 256, 0.0}, {16, 256, 0.0}};
  for (auto _ : state) {
    const FingerprintSlamResult e = run_fingerprint_slam(run, exhaustive);
    state.counters["exhaustive_candidates"] = double(e.candidates.size());
    state.counters["exhaustive_loops"] = double(e.loop_closures.size());
    state.counters["exhaustive_search_cpu_s"] = e.cpu_times.candidates_s + e.cpu_times.classify_s;
    for (const Setting& s : settings) {
      FingerprintConfig indexed = scalable();
      indexed.index_candidates_per_query = s.partners;
      indexed.index_max_posting = s.cap;
      indexed.index_visit_window_m = s.window_m;
      const FingerprintSlamResult x = run_fingerprint_slam(run, indexed);
      const std::set<LoopCandidate> found(x.candidates.begin(), x.candidates.end());
      std::size_t hits = 0;
      for (const LoopCandidate& c : e.candidates) hits += found.count(c);
      std::vector<LoopCandidate> screened;
      for (const LoopClosure& l : x.loop_closures) screened.push_back(l.candidate);
      const std::string tag = "_" + std::to_string(s.partners) + "_" + std::to_string(s.cap) +
                              "_" + std::to_string(int(std::lround(10 * s.window_m)));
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
