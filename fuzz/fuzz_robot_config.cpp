// libFuzzer target: robot config YAML (strict keys, validated values). Parse or IoError /
// ConfigError; what parses must write as YAML that parses to the same YAML again.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/sim_config_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rfidslam;
  const std::string text(reinterpret_cast<const char*>(data), size);
  sim::RobotConfig config;
  try {
    config = io::parse_robot_config(text, "fuzz.yaml");
  } catch (const IoError&) {
    return 0;
  } catch (const ConfigError&) {
    return 0;
  }
  const std::string once = io::robot_config_yaml(config);
  if (io::robot_config_yaml(io::parse_robot_config(once, "again.yaml")) != once) std::abort();
  return 0;
}
