// Internal drawing helpers shared by map, plot and report rendering: a Cairo surface for a
// PNG or SVG file written atomically, colours and text.
#pragma once

#include <cairo.h>

#include <filesystem>
#include <functional>
#include <string>

#include "rfidslam/core/types.hpp"
#include "rfidslam/viz/color.hpp"
#include "rfidslam/viz/map_scene.hpp"

namespace rfidslam::viz::detail {

/// Creates a width x height surface of the file's format, calls draw, and writes the file
/// atomically. Throws IoError.
void draw_to_file(const std::filesystem::path& path,
                  int width_px,
                  int height_px,
                  const std::function<void(cairo_t*)>& draw);

void set_color(cairo_t* cr, const Color& c);

/// Width of text in the current font [px].
double text_width(cairo_t* cr, const std::string& text);

enum class Align { kLeft, kCenter, kRight };
/// Draws text with its baseline at y, aligned horizontally at x.
void draw_text(cairo_t* cr, const std::string& text, double x, double y, Align align);

/// Selects the sans-serif font at a size [px].
void use_font(cairo_t* cr, double size_px, bool bold = false);

/// Width of text at a font size, measured without a target surface.
double measure_text(const std::string& text, double size_px);

/// Fills a marker centred at (x, y) of the given diameter, outlined in a darker shade.
void draw_marker(
    cairo_t* cr, Marker marker, double x, double y, double size_px, const Color& color);

}  // namespace rfidslam::viz::detail
