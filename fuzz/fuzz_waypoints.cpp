// libFuzzer target: waypoint files ("x y" per line). Parse or IoError; what parses is a
// non-empty list of finite points.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/sim_config_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rfidslam;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<Vec2> points;
  try {
    points = io::parse_waypoints(text, "fuzz.txt");
  } catch (const IoError&) {
    return 0;
  }
  if (points.empty()) std::abort();
  for (const Vec2& p : points) {
    if (!p.allFinite()) std::abort();
  }
  return 0;
}
