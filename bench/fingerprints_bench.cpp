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

/// Share of the exhaustive search's candidates (p >= theta_p, before screening) and of its
/// screened loop closures that the inverted index also proposes, at the scale setting (4
/// partners, 32 postings per tag) and at the library defaults (16, 256) and a wide cap (16,
/// 4096); and the searches' wall times (exhaustive / index: the same-run ratio).
void BM_IndexRecallVsExhaustive(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Run run = synthetic_uhf_run(warehouse(n));
  FingerprintConfig exhaustive = scalable();
  exhaustive.search = CandidateSearch::kExhaustive;
  const std::vector<std::pair<std::size_t, std::size_t>> settings = {{4, 32}, {16, 256}, {16, 4096}};
  for (auto _ : state) {
    const FingerprintSlamResult e = run_fingerprint_slam(run, exhaustive);
    state.counters["exhaustive_candidates"] = double(e.candidates.size());
    state.counters["exhaustive_loops"] = double(e.loop_closures.size());
    state.counters["exhaustive_search_s"] = e.times.candidates_s + e.times.classify_s;
    for (const auto& [partners, cap] : settings) {
      FingerprintConfig indexed = scalable();
      indexed.index_candidates_per_query = partners;
      indexed.index_max_posting = cap;
      const FingerprintSlamResult x = run_fingerprint_slam(run, indexed);
      const std::set<LoopCandidate> found(x.candidates.begin(), x.candidates.end());
      std::size_t hits = 0;
      for (const LoopCandidate& c : e.candidates) hits += found.count(c);
      // A screened exhaustive loop closure counts as found if the index has a candidate whose
      // outgoing node lies within one screening window of it and pairs the same place (j too).
      std::size_t loops_found = 0;
      for (const LoopClosure& l : e.loop_closures) {
        for (const LoopCandidate& c : x.candidates) {
          const auto near = [&](std::size_t a, std::size_t b) {
            return std::abs(double(a) - double(b)) <= 4.0;  // 4 inquiries = 1 m at 0.25 m spacing
          };
          if (near(c.i, l.candidate.i) && near(c.j, l.candidate.j)) {
            ++loops_found;
            break;
          }
        }
      }
      const std::string tag = "_" + std::to_string(partners) + "_" + std::to_string(cap);
      state.counters["recall" + tag] =
          e.candidates.empty() ? 1.0 : double(hits) / double(e.candidates.size());
      state.counters["loop_recall" + tag] =
          e.loop_closures.empty() ? 1.0 : double(loops_found) / double(e.loop_closures.size());
      state.counters["index_search_s" + tag] = x.times.candidates_s + x.times.classify_s;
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
