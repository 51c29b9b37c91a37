// libFuzzer target: ROS map_server YAML. Parse, or IoError (YAML syntax) / ConfigError (fields).
#include <cstdint>
#include <string>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/map_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rfidslam;
  try {
    const io::MapMetadata m =
        io::parse_map_yaml(std::string(reinterpret_cast<const char*>(data), size), "f.yaml");
    (void)io::parse_map_yaml(io::format_map_yaml(m), "again.yaml");
  } catch (const IoError&) {
  } catch (const ConfigError&) {
  }
  return 0;
}
