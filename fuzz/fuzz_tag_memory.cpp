// libFuzzer target: the HF tag memory decoder on arbitrary bytes. It must never crash or read
// out of bounds (run with ASan), a rejected image must deliver no content, and an accepted one
// only bounded counts, cells within the largest radius a reader accepts and valid robot ids, and
// (version 2) a coarse window of at most 32 x 32 cells that holds the tag.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "rfidslam/explore/tag_codec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rfidslam::explore;
  const TagCodecConfig config{.resolution_m = 0.5, .epsilon_m = 5.0};
  const DecodeResult result = decode_tag(std::span<const std::uint8_t>(data, size), config);
  if (result.status != DecodeStatus::kOk) {
    if (result.content) std::abort();  // rejected images never deliver content
    return 0;
  }
  const TagContent& content = *result.content;
  if (content.visited.size() > 255 || content.frontiers.size() > 255) std::abort();
  for (const auto& f : content.frontiers) {
    if (!(f.norm() <= config.max_epsilon_m + 2.0)) std::abort();
  }
  for (const auto& v : content.visited) {
    if (!(v.offset_m.norm() <= config.max_epsilon_m + 2.0) || v.robot.value >= 16) std::abort();
  }
  // A version 2 window: bounded side, one flag per cell, the tag inside the window.
  const CoarseWindow& w = content.coarse;
  if (w.cells < 0 || w.cells > kMaxCoarseCells) std::abort();
  if (w.explored.size() != static_cast<std::size_t>(w.cells * w.cells)) std::abort();
  if (w.cells > 0) {
    const double side = w.cells * w.cell_m;
    if (!(w.cell_m > 0.0) || w.corner_m.x() > 0.0 || w.corner_m.y() > 0.0 ||
        w.corner_m.x() < -side - 1e-9 || w.corner_m.y() < -side - 1e-9) {
      std::abort();
    }
    for (const std::uint8_t e : w.explored) {
      if (e > 1) std::abort();
    }
  }
  return 0;
}
