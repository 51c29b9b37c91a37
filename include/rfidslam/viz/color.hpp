// Colours for drawing: RGBA in [0, 1], 8-bit RGB cells for rasters, and a fixed palette of
// distinguishable colours for series and trajectories.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace rfidslam::viz {

struct Color {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
  double a = 1.0;
  bool operator==(const Color&) const = default;
};

/// One raster cell.
struct Rgb8 {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  bool operator==(const Rgb8&) const = default;
};

/// A colour from 8-bit components.
constexpr Color rgb(int r, int g, int b, double a = 1.0) {
  return {r / 255.0, g / 255.0, b / 255.0, a};
}
Rgb8 to_rgb8(const Color& c);
Color to_color(const Rgb8& c);
/// "#rrggbb".
std::string to_hex(const Color& c);

/// The i-th colour of a palette of 10 (Tableau 10), repeating.
Color palette_color(std::size_t i);

}  // namespace rfidslam::viz
