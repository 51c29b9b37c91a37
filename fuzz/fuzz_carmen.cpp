// libFuzzer target: CARMEN laser logs (FLASER, ROBOTLASER1, ODOM). Parse or IoError; what
// parses is a run whose scans are in time order and whose beams are finite or "no return".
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
    run = io::parse_carmen_log(text, "fuzz.log");
  } catch (const IoError&) {
    return 0;
  }
  if (run.scans.empty()) std::abort();  // a log without laser lines must be an error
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
