// libFuzzer target: TORO text. Parse, or IoError; what parses writes and parses again.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/graph_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rfidslam;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  graph::PoseGraph g;
  try {
    g = io::parse_graph(text, io::GraphFormat::kToro, "fuzz.graph");
  } catch (const IoError&) {
    return 0;
  }
  const graph::PoseGraph back =
      io::parse_graph(io::format_graph(g, io::GraphFormat::kToro), io::GraphFormat::kToro);
  if (back.vertex_count() != g.vertex_count() || back.edge_count() != g.edge_count()) std::abort();
  return 0;
}
