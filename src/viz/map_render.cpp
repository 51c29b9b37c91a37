#include "rfidslam/viz/map_render.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "canvas.hpp"
#include "rfidslam/core/gaussian.hpp"

namespace rfidslam::viz {
namespace {

using detail::Align;

constexpr double kLegendFontPx = 12.0;
constexpr double kTitleFontPx = 15.0;
constexpr int kTitleHeightPx = 24;
constexpr int kScaleBarHeightPx = 30;
constexpr int kLegendRowPx = 18;
constexpr double kSwatchPx = 22.0;
constexpr double kEntryGapPx = 18.0;

/// What a legend entry looks like.
struct LegendItem {
  enum class Kind { kSwatch, kLine, kMarker };
  Kind kind = Kind::kSwatch;
  std::string name;
  Color color;
  double width_px = 1.0;
  Marker marker = Marker::kCircle;
  double width_of_entry = 0.0;  ///< [px], filled in by measure
};

std::vector<LegendItem> legend_items(const MapScene& scene) {
  std::vector<LegendItem> items;
  if (scene.background) {
    for (const LegendEntry& e : scene.background->legend) {
      items.push_back({LegendItem::Kind::kSwatch, e.name, e.color});
    }
  }
  for (const Segments& s : scene.edges) {
    items.push_back({LegendItem::Kind::kLine, s.name, s.color, s.width_px});
  }
  for (const Polyline& t : scene.trajectories) {
    items.push_back({LegendItem::Kind::kLine, t.name, t.color, t.width_px});
  }
  for (const PointSet& p : scene.points) {
    items.push_back({LegendItem::Kind::kMarker, p.name, p.color, 1.0, p.marker});
  }
  for (LegendItem& item : items) {
    item.width_of_entry =
        kSwatchPx + 6.0 + detail::measure_text(item.name, kLegendFontPx) + kEntryGapPx;
  }
  return items;
}

/// Legend rows: items flow left to right and wrap at the available width.
std::vector<std::vector<const LegendItem*>> legend_rows(const std::vector<LegendItem>& items,
                                                        double available_px) {
  std::vector<std::vector<const LegendItem*>> rows;
  double used = 0.0;
  for (const LegendItem& item : items) {
    if (rows.empty() || (used + item.width_of_entry > available_px && !rows.back().empty())) {
      rows.emplace_back();
      used = 0.0;
    }
    rows.back().push_back(&item);
    used += item.width_of_entry;
  }
  return rows;
}

void extend_by_ellipse(Bounds& b, const PointMark& p, double sigma) {
  if (!p.cov) return;
  const Ellipse e = covariance_ellipse(*p.cov);
  const double r = sigma * e.major_sigma;
  b.extend(p.position + Vec2(r, r));
  b.extend(p.position - Vec2(r, r));
}

// Downsampling a raster keeps the darkest cell of each block, so thin walls stay visible.
int luminance(const Rgb8& c) { return 299 * c.r + 587 * c.g + 114 * c.b; }

cairo_surface_t* raster_surface(const GridMap<Rgb8>& cells, int factor) {
  const int w = (cells.width() + factor - 1) / factor;
  const int h = (cells.height() + factor - 1) / factor;
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int by = 0; by < h; ++by) {
    // Image row 0 is the top, i.e. the highest grid row.
    auto* row =
        reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(h - 1 - by) * stride);
    for (int bx = 0; bx < w; ++bx) {
      Rgb8 darkest{255, 255, 255};
      for (int y = by * factor; y < std::min(cells.height(), (by + 1) * factor); ++y) {
        for (int x = bx * factor; x < std::min(cells.width(), (bx + 1) * factor); ++x) {
          const Rgb8& c = cells.at({x, y});
          if (luminance(c) < luminance(darkest)) darkest = c;
        }
      }
      row[bx] = (std::uint32_t{darkest.r} << 16) | (std::uint32_t{darkest.g} << 8) | darkest.b;
    }
  }
  cairo_surface_mark_dirty(surface);
  return surface;
}

void draw_background(cairo_t* cr, const Background& bg, const MapLayout& layout) {
  const MapLimits& limits = bg.cells.limits();
  if (limits.cell_count() == 0) return;
  const double cell_px = limits.resolution_m() * layout.px_per_m;
  const int factor = std::max(1, static_cast<int>(std::floor(1.0 / cell_px)));
  cairo_surface_t* surface = raster_surface(bg.cells, factor);
  const Vec2 top_left = layout.to_pixel(limits.origin_m() + Vec2(0.0, limits.height_m()));
  cairo_save(cr);
  cairo_translate(cr, top_left.x(), top_left.y());
  cairo_scale(cr, cell_px * factor, cell_px * factor);
  cairo_set_source_surface(cr, surface, 0.0, 0.0);
  cairo_pattern_set_filter(cairo_get_source(cr),
                           factor > 1 ? CAIRO_FILTER_GOOD : CAIRO_FILTER_NEAREST);
  cairo_paint(cr);
  cairo_restore(cr);
  cairo_surface_destroy(surface);
}

void draw_edges(cairo_t* cr, const Segments& layer, const MapLayout& layout) {
  cairo_set_line_width(cr, layer.width_px);
  detail::set_color(cr, layer.color);
  for (const auto& [a, b] : layer.segments) {
    const Vec2 pa = layout.to_pixel(a);
    const Vec2 pb = layout.to_pixel(b);
    cairo_move_to(cr, pa.x(), pa.y());
    cairo_line_to(cr, pb.x(), pb.y());
  }
  cairo_stroke(cr);
}

void draw_polyline(cairo_t* cr, const Polyline& line, const MapLayout& layout) {
  if (line.points.empty()) return;
  cairo_set_line_width(cr, line.width_px);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  detail::set_color(cr, line.color);
  for (std::size_t i = 0; i < line.points.size(); ++i) {
    const Vec2 p = layout.to_pixel(line.points[i]);
    if (i == 0)
      cairo_move_to(cr, p.x(), p.y());
    else
      cairo_line_to(cr, p.x(), p.y());
  }
  if (line.points.size() == 1) cairo_rel_line_to(cr, 0.0, 0.0);  // a dot, by the round cap
  cairo_stroke(cr);
}

void draw_ellipse(cairo_t* cr,
                  const Vec2& center_px,
                  const Cov2& cov,
                  double sigma,
                  double px_per_m,
                  const Color& color) {
  const Ellipse e = covariance_ellipse(cov);
  const double major = std::max(sigma * e.major_sigma * px_per_m, 0.5);
  const double minor = std::max(sigma * e.minor_sigma * px_per_m, 0.5);
  cairo_save(cr);
  cairo_translate(cr, center_px.x(), center_px.y());
  cairo_rotate(cr, -e.angle_rad);  // image y points down
  cairo_scale(cr, major, minor);
  cairo_new_path(cr);
  cairo_arc(cr, 0.0, 0.0, 1.0, 0.0, 2.0 * kPi);
  cairo_restore(cr);
  cairo_set_line_width(cr, 1.0);
  detail::set_color(cr, {color.r, color.g, color.b, 0.8});
  cairo_stroke(cr);
}

void draw_points(cairo_t* cr, const PointSet& set, const MapLayout& layout, bool labels) {
  for (const PointMark& p : set.points) {
    const Vec2 px = layout.to_pixel(p.position);
    if (p.cov) draw_ellipse(cr, px, *p.cov, set.ellipse_sigma, layout.px_per_m, set.color);
    detail::draw_marker(cr, set.marker, px.x(), px.y(), set.size_px, set.color);
  }
  if (!labels) return;
  detail::use_font(cr, 10.0);
  detail::set_color(cr, rgb(20, 20, 20));
  for (const PointMark& p : set.points) {
    if (p.label.empty()) continue;
    const Vec2 px = layout.to_pixel(p.position);
    detail::draw_text(cr, p.label, px.x() + set.size_px / 2.0 + 2.0, px.y() - set.size_px / 2.0,
                      Align::kLeft);
  }
}

void draw_scale_bar(cairo_t* cr, const MapLayout& layout) {
  const double length_m = scale_bar_length_m(layout.bounds.max.x() - layout.bounds.min.x());
  const double x0 = layout.map_left_px;
  const double y = layout.map_top_px + layout.map_height_px + 18.0;
  const double x1 = x0 + length_m * layout.px_per_m;
  detail::set_color(cr, rgb(0, 0, 0));
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, x0, y - 5.0);
  cairo_line_to(cr, x0, y);
  cairo_line_to(cr, x1, y);
  cairo_line_to(cr, x1, y - 5.0);
  cairo_stroke(cr);
  detail::use_font(cr, kLegendFontPx);
  char text[32];
  std::snprintf(text, sizeof text, "%g m", length_m);
  detail::draw_text(cr, text, x1 + 6.0, y, Align::kLeft);
}

void draw_legend_symbol(cairo_t* cr, const LegendItem& item, double x, double y) {
  switch (item.kind) {
    case LegendItem::Kind::kSwatch:
      cairo_rectangle(cr, x, y - 6.0, kSwatchPx, 10.0);
      detail::set_color(cr, item.color);
      cairo_fill_preserve(cr);
      detail::set_color(cr, rgb(80, 80, 80));
      cairo_set_line_width(cr, 0.5);
      cairo_stroke(cr);
      break;
    case LegendItem::Kind::kLine:
      cairo_move_to(cr, x, y - 1.0);
      cairo_line_to(cr, x + kSwatchPx, y - 1.0);
      cairo_set_line_width(cr, std::max(item.width_px, 1.5));
      detail::set_color(cr, item.color);
      cairo_stroke(cr);
      break;
    case LegendItem::Kind::kMarker:
      detail::draw_marker(cr, item.marker, x + kSwatchPx / 2.0, y - 1.0, 8.0, item.color);
      break;
  }
}

void draw_legend(cairo_t* cr, const std::vector<LegendItem>& items, const MapLayout& layout) {
  const double top = layout.map_top_px + layout.map_height_px + kScaleBarHeightPx;
  const auto rows = legend_rows(items, layout.width_px - 2.0 * layout.map_left_px);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    double x = layout.map_left_px;
    const double y = top + kLegendRowPx * (static_cast<double>(r) + 0.7);
    for (const LegendItem* item : rows[r]) {
      draw_legend_symbol(cr, *item, x, y);
      detail::use_font(cr, kLegendFontPx);
      detail::set_color(cr, rgb(0, 0, 0));
      detail::draw_text(cr, item->name, x + kSwatchPx + 6.0, y + 3.0, Align::kLeft);
      x += item->width_of_entry;
    }
  }
}

}  // namespace

Bounds scene_bounds(const MapScene& scene) {
  Bounds b;
  if (scene.background && scene.background->cells.limits().cell_count() > 0) {
    const MapLimits& l = scene.background->cells.limits();
    b.extend(l.origin_m());
    b.extend(l.origin_m() + Vec2(l.width_m(), l.height_m()));
  }
  for (const Segments& s : scene.edges) {
    for (const auto& [p, q] : s.segments) {
      b.extend(p);
      b.extend(q);
    }
  }
  for (const Polyline& t : scene.trajectories) {
    for (const Vec2& p : t.points) b.extend(p);
  }
  for (const PointSet& set : scene.points) {
    for (const PointMark& p : set.points) {
      b.extend(p.position);
      extend_by_ellipse(b, p, set.ellipse_sigma);
    }
  }
  return b;
}

double scale_bar_length_m(double width_m) {
  const double target = std::max(width_m, 1e-9) / 5.0;
  const double power = std::pow(10.0, std::floor(std::log10(target)));
  for (const double step : {5.0, 2.0, 1.0}) {
    if (step * power <= target) return step * power;
  }
  return power;
}

MapLayout layout_map(const MapScene& scene, const MapRenderOptions& options) {
  if (options.max_width_px < 2 * options.margin_px + 10 || options.max_height_px < 10 ||
      options.margin_px < 0) {
    throw std::invalid_argument("layout_map: image too small for its margins");
  }
  MapLayout layout;
  Bounds b = scene_bounds(scene);
  if (b.empty()) b = {Vec2(-0.5, -0.5), Vec2(0.5, 0.5)};
  // At least 1 m each way, so a single point or a straight line still gets an area.
  for (int axis = 0; axis < 2; ++axis) {
    const double missing = std::max(0.0, 1.0 - (b.max(axis) - b.min(axis)));
    b.min(axis) -= missing / 2.0;
    b.max(axis) += missing / 2.0;
  }
  layout.bounds = b;
  const Vec2 size_m = b.max - b.min;
  const double max_map_w = options.max_width_px - 2.0 * options.margin_px;
  layout.px_per_m = std::min(max_map_w / size_m.x(), options.max_height_px / size_m.y());
  layout.map_width_px = static_cast<int>(std::ceil(size_m.x() * layout.px_per_m));
  layout.map_height_px = static_cast<int>(std::ceil(size_m.y() * layout.px_per_m));
  layout.map_left_px = options.margin_px;
  layout.map_top_px = options.margin_px + (scene.title.empty() ? 0 : kTitleHeightPx);
  layout.width_px = layout.map_width_px + 2 * options.margin_px;
  const std::vector<LegendItem> items =
      options.legend ? legend_items(scene) : std::vector<LegendItem>{};
  const std::size_t rows = legend_rows(items, layout.map_width_px).size();
  layout.footer_height_px = (options.scale_bar || !items.empty() ? kScaleBarHeightPx : 0) +
                            static_cast<int>(rows) * kLegendRowPx;
  layout.height_px =
      layout.map_top_px + layout.map_height_px + layout.footer_height_px + options.margin_px;
  return layout;
}

void render_map(const MapScene& scene,
                const std::filesystem::path& path,
                const MapRenderOptions& options) {
  const MapLayout layout = layout_map(scene, options);
  const std::vector<LegendItem> items =
      options.legend ? legend_items(scene) : std::vector<LegendItem>{};
  detail::draw_to_file(path, layout.width_px, layout.height_px, [&](cairo_t* cr) {
    detail::set_color(cr, rgb(255, 255, 255));
    cairo_paint(cr);
    if (!scene.title.empty()) {
      detail::use_font(cr, kTitleFontPx, true);
      detail::set_color(cr, rgb(0, 0, 0));
      detail::draw_text(cr, scene.title, layout.map_left_px, options.margin_px + 15.0,
                        Align::kLeft);
    }
    if (scene.background) draw_background(cr, *scene.background, layout);
    for (const Segments& s : scene.edges) draw_edges(cr, s, layout);
    for (const Polyline& t : scene.trajectories) draw_polyline(cr, t, layout);
    for (const PointSet& p : scene.points) draw_points(cr, p, layout, options.labels);
    if (options.scale_bar) draw_scale_bar(cr, layout);
    if (!items.empty()) draw_legend(cr, items, layout);
  });
}

}  // namespace rfidslam::viz
