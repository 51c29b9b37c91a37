// Angle helpers: wrapping to (-pi, pi] and degree conversion.
#pragma once

#include <cmath>
#include <numbers>

namespace rfidslam {

inline constexpr double kPi = std::numbers::pi;

/// Wraps an angle to (-pi, pi]. Send every angle difference through it.
inline double wrap_angle(double angle_rad) {
  double a = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

/// Degrees to radians.
constexpr double deg_to_rad(double deg) { return deg * kPi / 180.0; }
/// Radians to degrees.
constexpr double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

}  // namespace rfidslam
