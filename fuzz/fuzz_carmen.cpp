// libFuzzer target: CARMEN laser logs (FLASER, ROBOTLASER1, ODOM). Parse or IoError; what
// parses is a run whose scans are in time order and whose beams are finite or "no return".
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/carmen.hpp"
#include "run_checks.hpp"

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
  fuzz::check_scans(run);
  return 0;
}
