// libFuzzer target: the xiaofeng419 laser JSON. Parse or IoError; what parses has finite
// ranges in time order.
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
    run = io::parse_scan_json(text, "fuzz.json");
  } catch (const IoError&) {
    return 0;
  }
  fuzz::check_scans(run);
  return 0;
}
