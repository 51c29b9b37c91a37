// Wheel-encoder error model and the five named odometry noise levels (Kleiner 2006, Fig. 3:
// "five different levels of noise"), from nearly clean to worse than the Intel lab robot.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace rfidslam::sim {

/// How the encoders misreport the wheels' travel. Systematic errors are drawn once per run;
/// random errors per control step, scaled with sqrt(travel) so that they do not depend on the
/// step length (a random walk per metre).
struct OdometryNoise {
  double scale_sigma = 0.0;     ///< per-wheel systematic scale error, std [-]
  double track_sigma = 0.0;     ///< systematic error of the effective track, std [-]
  double wheel_sigma_m = 0.0;   ///< random wheel travel error, std [m per sqrt(m)]
  double turn_sigma_rad = 0.0;  ///< random skid on turning, std [rad per sqrt(rad)]
  void validate() const;
};

/// Named levels, increasing noise.
enum class OdometryNoiseLevel { kClean, kLow, kMedium, kHigh, kBad };

inline constexpr std::array<OdometryNoiseLevel, 5> kOdometryNoiseLevels = {
    OdometryNoiseLevel::kClean, OdometryNoiseLevel::kLow, OdometryNoiseLevel::kMedium,
    OdometryNoiseLevel::kHigh, OdometryNoiseLevel::kBad};

/// The noise of a level (values and their measured drift in docs/simulation.md).
OdometryNoise odometry_noise(OdometryNoiseLevel level);

/// "clean", "low", "medium", "high", "bad".
std::string_view to_string(OdometryNoiseLevel level);
std::optional<OdometryNoiseLevel> parse_odometry_noise_level(std::string_view name);

}  // namespace rfidslam::sim
