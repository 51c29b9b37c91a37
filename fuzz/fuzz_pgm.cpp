// libFuzzer target: PGM images (P2, P5, 8/16 bit) and map_server's pixel rule on them.
#include <cstdint>
#include <string_view>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/map_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rfidslam;
  try {
    const io::GrayImage img =
        io::parse_pgm(std::string_view(reinterpret_cast<const char*>(data), size), "f.pgm");
    io::MapMetadata m;
    m.mode = size % 2 ? io::MapMode::kScale : io::MapMode::kTrinary;
    (void)io::occupancy_from_image(img, m);
  } catch (const IoError&) {
  }
  return 0;
}
