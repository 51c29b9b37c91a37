// The five odometry noise levels. Values were chosen so that the measured drift per metre
// (docs/simulation.md, test OdometryNoise.LevelsSpanCleanToWorseThanIntel) spans nearly clean
// to worse than the Intel lab robot.
#include "rfidslam/sim/odometry_noise.hpp"

#include <cmath>
#include <string>

#include "rfidslam/core/errors.hpp"

namespace rfidslam::sim {

namespace {

void require_non_negative(double value, const char* field) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    throw ConfigError(std::string("encoders.noise.") + field + ": must be finite and >= 0");
  }
}

}  // namespace

void OdometryNoise::validate() const {
  require_non_negative(scale_sigma, "scale_sigma");
  require_non_negative(track_sigma, "track_sigma");
  require_non_negative(wheel_sigma_m, "wheel_sigma_m");
  require_non_negative(turn_sigma_rad, "turn_sigma_rad");
}

OdometryNoise odometry_noise(OdometryNoiseLevel level) {
  switch (level) {
    case OdometryNoiseLevel::kClean:
      return {.scale_sigma = 0.0005,
              .track_sigma = 0.001,
              .wheel_sigma_m = 0.0005,
              .turn_sigma_rad = 0.001};
    case OdometryNoiseLevel::kLow:
      return {.scale_sigma = 0.003,
              .track_sigma = 0.01,
              .wheel_sigma_m = 0.003,
              .turn_sigma_rad = 0.01};
    case OdometryNoiseLevel::kMedium:
      return {.scale_sigma = 0.008,
              .track_sigma = 0.03,
              .wheel_sigma_m = 0.008,
              .turn_sigma_rad = 0.03};
    case OdometryNoiseLevel::kHigh:
      return {
          .scale_sigma = 0.02, .track_sigma = 0.06, .wheel_sigma_m = 0.02, .turn_sigma_rad = 0.06};
    case OdometryNoiseLevel::kBad:
      return {
          .scale_sigma = 0.04, .track_sigma = 0.12, .wheel_sigma_m = 0.08, .turn_sigma_rad = 0.12};
  }
  return {};
}

std::string_view to_string(OdometryNoiseLevel level) {
  switch (level) {
    case OdometryNoiseLevel::kClean:
      return "clean";
    case OdometryNoiseLevel::kLow:
      return "low";
    case OdometryNoiseLevel::kMedium:
      return "medium";
    case OdometryNoiseLevel::kHigh:
      return "high";
    case OdometryNoiseLevel::kBad:
      return "bad";
  }
  return "?";
}

std::optional<OdometryNoiseLevel> parse_odometry_noise_level(std::string_view name) {
  for (const OdometryNoiseLevel level : kOdometryNoiseLevels) {
    if (to_string(level) == name) return level;
  }
  return std::nullopt;
}

}  // namespace rfidslam::sim
