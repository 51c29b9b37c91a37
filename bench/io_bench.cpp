// io benchmarks: parsing the largest shared pose graphs and writing them back as g2o text.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "rfidslam/io/graph_io.hpp"
#include "rfidslam/io/text_reader.hpp"

namespace {

std::filesystem::path shared_graph(const char* name) {
  return std::filesystem::path(RFIDSLAM_SHARED_DIR) / "datasets" / "posegraph" / name;
}

void parse_shared_graph(benchmark::State& state, const char* name) {
  const std::filesystem::path path = shared_graph(name);
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("shared dataset absent");
    return;
  }
  const std::string text = rfidslam::io::read_text_file(path);
  for (auto _ : state) {
    benchmark::DoNotOptimize(rfidslam::io::parse_graph(text, rfidslam::io::GraphFormat::kG2o));
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}

void BM_ParseAis2klinik(benchmark::State& state) {
  parse_shared_graph(state, "sesync_ais2klinik.g2o");
}
BENCHMARK(BM_ParseAis2klinik)->Unit(benchmark::kMillisecond);

void BM_ParseCity10000(benchmark::State& state) {
  parse_shared_graph(state, "sesync_city10000.g2o");
}
BENCHMARK(BM_ParseCity10000)->Unit(benchmark::kMillisecond);

void BM_ReadGraphAis2klinik(benchmark::State& state) {
  const std::filesystem::path path = shared_graph("sesync_ais2klinik.g2o");
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("shared dataset absent");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(rfidslam::io::read_graph(path));
}
BENCHMARK(BM_ReadGraphAis2klinik)->Unit(benchmark::kMillisecond);

void BM_FormatAis2klinik(benchmark::State& state) {
  const std::filesystem::path path = shared_graph("sesync_ais2klinik.g2o");
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("shared dataset absent");
    return;
  }
  const rfidslam::graph::PoseGraph graph = rfidslam::io::read_graph(path);
  for (auto _ : state) {
    benchmark::DoNotOptimize(rfidslam::io::format_graph(graph, rfidslam::io::GraphFormat::kG2o));
  }
}
BENCHMARK(BM_FormatAis2klinik)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
