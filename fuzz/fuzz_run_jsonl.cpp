// libFuzzer target: run-folder JSON Lines streams. The first byte picks the stream; the rest
// is the file. Parse or IoError; what parses must format and re-parse to the same text.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/run_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rfidslam;
  if (size == 0) return 0;
  const io::RunStream stream = io::kRunStreams[data[0] % io::kRunStreams.size()];
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  Run run;
  try {
    io::parse_run_stream(text, stream, "fuzz.jsonl", run);
  } catch (const IoError&) {
    return 0;
  }
  const std::string once = io::format_run_stream(run, stream);
  Run again;
  io::parse_run_stream(once, stream, "again.jsonl", again);
  if (io::format_run_stream(again, stream) != once) std::abort();
  return 0;
}
