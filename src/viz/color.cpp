#include "rfidslam/viz/color.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace rfidslam::viz {
namespace {

std::uint8_t to_byte(double v) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
}

}  // namespace

Rgb8 to_rgb8(const Color& c) { return {to_byte(c.r), to_byte(c.g), to_byte(c.b)}; }

Color to_color(const Rgb8& c) { return rgb(c.r, c.g, c.b); }

std::string to_hex(const Color& c) {
  const Rgb8 b = to_rgb8(c);
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", b.r, b.g, b.b);
  return buffer;
}

Color palette_color(std::size_t i) {
  static constexpr std::array<Color, 10> kTableau10{
      rgb(31, 119, 180),  rgb(255, 127, 14), rgb(44, 160, 44),   rgb(214, 39, 40),
      rgb(148, 103, 189), rgb(140, 86, 75),  rgb(227, 119, 194), rgb(127, 127, 127),
      rgb(188, 189, 34),  rgb(23, 190, 207)};
  return kTableau10[i % kTableau10.size()];
}

}  // namespace rfidslam::viz
