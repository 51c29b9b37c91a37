#include "canvas.hpp"

#include <cairo-svg.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <map>
#include <memory>
#include <string_view>

#include "rfidslam/core/angle.hpp"
#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/atomic_file.hpp"
#include "rfidslam/viz/image_file.hpp"

namespace rfidslam::viz {

ImageFormat image_format_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".png") return ImageFormat::kPng;
  if (ext == ".svg") return ImageFormat::kSvg;
  throw IoError(path.string(), 0, "", "unknown image format '" + ext + "' (use .png or .svg)");
}

namespace detail {
namespace {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* cr) const { cairo_destroy(cr); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void check(cairo_status_t status, const std::filesystem::path& path) {
  if (status != CAIRO_STATUS_SUCCESS) {
    throw IoError(path.string(), 0, "", std::string("cairo: ") + cairo_status_to_string(status));
  }
}

// Cairo names SVG elements after process-wide counters (id="surface174", "#image5"), so the
// same drawing gives different bytes the second time. Renumber them in order of appearance.
std::string normalized_svg_ids(const std::string& svg) {
  static constexpr std::array<std::string_view, 6> kPrefixes{"surface", "image", "source-",
                                                             "pattern", "clip",  "mask"};
  std::map<std::string, std::size_t, std::less<>> numbers;
  std::string out;
  out.reserve(svg.size());
  std::size_t i = 0;
  while (i < svg.size()) {
    const std::size_t lead = svg.compare(i, 4, "id=\"") == 0 ? 4 : svg[i] == '#' ? 1 : 0;
    std::size_t digits_at = 0;
    std::string_view prefix;
    if (lead > 0) {
      for (const std::string_view p : kPrefixes) {
        if (svg.compare(i + lead, p.size(), p) == 0) {
          prefix = p;
          digits_at = i + lead + p.size();
          break;
        }
      }
    }
    std::size_t end = digits_at;
    while (!prefix.empty() && end < svg.size() &&
           std::isdigit(static_cast<unsigned char>(svg[end])))
      ++end;
    if (prefix.empty() || end == digits_at) {
      out += svg[i++];
      continue;
    }
    const std::string key = svg.substr(i + lead, end - (i + lead));
    const auto [it, inserted] = numbers.try_emplace(key, numbers.size() + 1);
    out.append(svg, i, lead + prefix.size());
    out += std::to_string(it->second);
    i = end;
  }
  return out;
}

void draw_on(cairo_surface_t* surface,
             const std::function<void(cairo_t*)>& draw,
             const std::filesystem::path& path) {
  const ContextPtr cr(cairo_create(surface));
  draw(cr.get());
  check(cairo_status(cr.get()), path);
}

}  // namespace

void draw_to_file(const std::filesystem::path& path,
                  int width_px,
                  int height_px,
                  const std::function<void(cairo_t*)>& draw) {
  const ImageFormat format = image_format_of(path);
  std::string bytes;
  if (format == ImageFormat::kSvg) {
    const SurfacePtr surface(cairo_svg_surface_create_for_stream(
        append_to_string, &bytes, static_cast<double>(width_px), static_cast<double>(height_px)));
    check(cairo_surface_status(surface.get()), path);
    draw_on(surface.get(), draw, path);
    cairo_surface_finish(surface.get());
    check(cairo_surface_status(surface.get()), path);
  } else {
    const SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_px, height_px));
    check(cairo_surface_status(surface.get()), path);
    draw_on(surface.get(), draw, path);
    check(cairo_surface_write_to_png_stream(surface.get(), append_to_string, &bytes), path);
  }
  io::write_file_atomic(path, format == ImageFormat::kSvg ? normalized_svg_ids(bytes) : bytes);
}

void set_color(cairo_t* cr, const Color& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

double text_width(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  return extents.x_advance;
}

void draw_text(cairo_t* cr, const std::string& text, double x, double y, Align align) {
  const double w = text_width(cr, text);
  const double shift = align == Align::kLeft ? 0.0 : align == Align::kCenter ? w / 2.0 : w;
  cairo_move_to(cr, x - shift, y);
  cairo_show_text(cr, text.c_str());
}

void use_font(cairo_t* cr, double size_px, bool bold) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size_px);
}

double measure_text(const std::string& text, double size_px) {
  const SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1));
  const ContextPtr cr(cairo_create(surface.get()));
  use_font(cr.get(), size_px);
  return text_width(cr.get(), text);
}

void draw_marker(
    cairo_t* cr, Marker marker, double x, double y, double size_px, const Color& color) {
  const double r = size_px / 2.0;
  cairo_new_path(cr);
  switch (marker) {
    case Marker::kCircle:
      cairo_arc(cr, x, y, r, 0.0, 2.0 * kPi);
      break;
    case Marker::kSquare:
      cairo_rectangle(cr, x - r, y - r, size_px, size_px);
      break;
    case Marker::kTriangle:
      cairo_move_to(cr, x, y - r);
      cairo_line_to(cr, x + r, y + r);
      cairo_line_to(cr, x - r, y + r);
      cairo_close_path(cr);
      break;
    case Marker::kDiamond:
      cairo_move_to(cr, x, y - r);
      cairo_line_to(cr, x + r, y);
      cairo_line_to(cr, x, y + r);
      cairo_line_to(cr, x - r, y);
      cairo_close_path(cr);
      break;
    case Marker::kCross:
      cairo_set_line_width(cr, std::max(2.0, size_px / 4.0));
      cairo_move_to(cr, x - r, y - r);
      cairo_line_to(cr, x + r, y + r);
      cairo_move_to(cr, x + r, y - r);
      cairo_line_to(cr, x - r, y + r);
      set_color(cr, color);
      cairo_stroke(cr);
      return;
  }
  set_color(cr, color);
  cairo_fill_preserve(cr);
  cairo_set_line_width(cr, 1.0);
  set_color(cr, {color.r * 0.5, color.g * 0.5, color.b * 0.5, color.a});
  cairo_stroke(cr);
}

}  // namespace detail
}  // namespace rfidslam::viz
