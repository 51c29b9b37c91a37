// libFuzzer target: the xiaofeng419 laser JSON. Parse or IoError; what parses has finite
// ranges in time order.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/carmen.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rfidslam;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Run run;
  try {
    run = io::parse_scan_json(text, "fuzz.json");
  } catch (const IoError&) {
    return 0;
  }
  for (std::size_t i = 1; i < run.scans.size(); ++i) {
    if (run.scans[i].t_s < run.scans[i - 1].t_s) std::abort();
  }
  for (const LaserScan& scan : run.scans) {
    for (const float r : scan.ranges_m) {
      if (!std::isfinite(r)) std::abort();
    }
  }
  return 0;
}
