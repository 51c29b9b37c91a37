// libFuzzer target: Kümmerle et al. relation files. Parse or IoError; what parses is finite.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/carmen.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rfidslam;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<io::LogRelation> relations;
  try {
    relations = io::parse_relations(text, "fuzz.relations");
  } catch (const IoError&) {
    return 0;
  }
  for (const io::LogRelation& r : relations) {
    const bool finite = std::isfinite(r.t1_s) && std::isfinite(r.t2_s) &&
                        std::isfinite(r.T_1_2.x()) && std::isfinite(r.T_1_2.y()) &&
                        std::isfinite(r.T_1_2.yaw());
    if (!finite) std::abort();
  }
  return 0;
}
