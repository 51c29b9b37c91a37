// libFuzzer target: saved slip-detector models ("rfidslam-slip-model 1"). Parse or IoError;
// what parses must write and parse again to the same text.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/tracking/slip_detector.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rfidslam;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  tracking::SlipModel model;
  try {
    model = tracking::slip_model_from_text(text, "fuzz.model");
  } catch (const IoError&) {
    return 0;
  }
  const std::string once = tracking::slip_model_to_text(model);
  if (tracking::slip_model_to_text(tracking::slip_model_from_text(once, "again")) != once) {
    std::abort();
  }
  return 0;
}
