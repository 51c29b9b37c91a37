// libFuzzer target: GTSAM text (ODOMETRY, LANDMARK; initial values composed). Parse or IoError.
#include <cstdint>
#include <string_view>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/graph_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rfidslam;
  try {
    const graph::PoseGraph g = io::parse_graph(
        std::string_view(reinterpret_cast<const char*>(data), size), io::GraphFormat::kGtsam,
        "fuzz.txt");
    (void)io::format_graph(g, io::GraphFormat::kG2o);
  } catch (const IoError&) {
  }
  return 0;
}
