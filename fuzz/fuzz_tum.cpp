// libFuzzer target: TUM trajectories. Parse or IoError; what parses writes and parses again.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/tum_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rfidslam;
  std::vector<StampedPose> poses;
  try {
    poses = io::parse_tum(std::string_view(reinterpret_cast<const char*>(data), size), "f.tum");
  } catch (const IoError&) {
    return 0;
  }
  if (io::parse_tum(io::format_tum(poses)).size() != poses.size()) std::abort();
  return 0;
}
