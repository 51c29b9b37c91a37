#include "rfidslam/viz/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "canvas.hpp"

namespace rfidslam::viz {
namespace {

using detail::Align;

constexpr double kLeftPx = 70.0;
constexpr double kRightPx = 20.0;
constexpr double kTopPx = 36.0;
constexpr double kBottomPx = 50.0;
constexpr double kFontPx = 12.0;
constexpr double kCapPx = 4.0;  // half width of an error bar's cap

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void extend(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

/// The plot area in pixels and the data ranges it shows.
struct Frame {
  double left = 0.0, top = 0.0, right = 0.0, bottom = 0.0;
  std::vector<double> x_ticks, y_ticks;
  double x_lo = 0.0, x_hi = 1.0, y_lo = 0.0, y_hi = 1.0;
  double px(double x) const { return left + (x - x_lo) / (x_hi - x_lo) * (right - left); }
  double py(double y) const { return bottom - (y - y_lo) / (y_hi - y_lo) * (bottom - top); }
};

Range padded(Range r) {
  if (!(r.lo <= r.hi)) return {0.0, 1.0};
  if (r.hi - r.lo < 1e-12) {
    const double pad = std::max(std::abs(r.lo) * 0.1, 0.5);
    return {r.lo - pad, r.hi + pad};
  }
  return r;
}

Frame make_frame(const PlotOptions& o, Range x, Range y, bool x_ticks_from_data) {
  Frame f;
  f.left = kLeftPx;
  f.top = kTopPx;
  f.right = o.width_px - kRightPx;
  f.bottom = o.height_px - kBottomPx;
  y = padded(y);
  f.y_ticks = nice_ticks(y.lo, y.hi, 6);
  f.y_lo = f.y_ticks.front();
  f.y_hi = f.y_ticks.back();
  x = padded(x);
  if (x_ticks_from_data) {
    f.x_ticks = nice_ticks(x.lo, x.hi, 8);
    f.x_lo = f.x_ticks.front();
    f.x_hi = f.x_ticks.back();
  } else {
    f.x_lo = x.lo;
    f.x_hi = x.hi;
  }
  return f;
}

double step_of(const std::vector<double>& ticks) {
  return ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
}

void draw_axes(cairo_t* cr,
               const Frame& f,
               const std::string& title,
               const std::string& x_label,
               const std::string& y_label) {
  detail::set_color(cr, rgb(255, 255, 255));
  cairo_paint(cr);
  cairo_set_line_width(cr, 1.0);
  detail::set_color(cr, rgb(225, 225, 225));
  for (const double y : f.y_ticks) {
    cairo_move_to(cr, f.left, f.py(y));
    cairo_line_to(cr, f.right, f.py(y));
  }
  cairo_stroke(cr);
  detail::set_color(cr, rgb(0, 0, 0));
  cairo_rectangle(cr, f.left, f.top, f.right - f.left, f.bottom - f.top);
  cairo_stroke(cr);
  detail::use_font(cr, kFontPx);
  for (const double y : f.y_ticks) {
    cairo_move_to(cr, f.left - 5.0, f.py(y));
    cairo_line_to(cr, f.left, f.py(y));
    cairo_stroke(cr);
    detail::draw_text(cr, tick_label(y, step_of(f.y_ticks)), f.left - 8.0, f.py(y) + 4.0,
                      Align::kRight);
  }
  for (const double x : f.x_ticks) {
    cairo_move_to(cr, f.px(x), f.bottom);
    cairo_line_to(cr, f.px(x), f.bottom + 5.0);
    cairo_stroke(cr);
    detail::draw_text(cr, tick_label(x, step_of(f.x_ticks)), f.px(x), f.bottom + 18.0,
                      Align::kCenter);
  }
  detail::draw_text(cr, x_label, (f.left + f.right) / 2.0, f.bottom + 38.0, Align::kCenter);
  cairo_save(cr);
  cairo_translate(cr, 16.0, (f.top + f.bottom) / 2.0);
  cairo_rotate(cr, -kPi / 2.0);
  detail::draw_text(cr, y_label, 0.0, 0.0, Align::kCenter);
  cairo_restore(cr);
  detail::use_font(cr, 15.0, true);
  detail::draw_text(cr, title, (f.left + f.right) / 2.0, 22.0, Align::kCenter);
}

void draw_error_bar(cairo_t* cr, double x_px, double y_lo_px, double y_hi_px, double cap_px) {
  cairo_move_to(cr, x_px, y_lo_px);
  cairo_line_to(cr, x_px, y_hi_px);
  cairo_move_to(cr, x_px - cap_px, y_lo_px);
  cairo_line_to(cr, x_px + cap_px, y_lo_px);
  cairo_move_to(cr, x_px - cap_px, y_hi_px);
  cairo_line_to(cr, x_px + cap_px, y_hi_px);
  cairo_stroke(cr);
}

struct LegendLine {
  std::string name;
  Color color;
  bool box = false;
};

std::vector<LegendLine> named_lines(const std::vector<LegendLine>& lines) {
  std::vector<LegendLine> named;
  for (const LegendLine& l : lines) {
    if (!l.name.empty()) named.push_back(l);
  }
  return named;
}

/// The legend's box in pixels: where it starts and how large it is.
struct LegendBox {
  double x0 = 0.0, y0 = 0.0, w = 0.0, h = 0.0;
  bool contains(double x, double y) const { return x >= x0 && x <= x0 + w && y >= y0 && y <= y0 + h; }
};

enum class Corner { kTopRight, kTopLeft, kBottomRight, kBottomLeft };

LegendBox legend_box(cairo_t* cr, const Frame& f, const std::vector<LegendLine>& named,
                     Corner corner) {
  detail::use_font(cr, kFontPx);
  double text_w = 0.0;
  for (const LegendLine& l : named) text_w = std::max(text_w, detail::text_width(cr, l.name));
  LegendBox b{.w = text_w + 40.0, .h = 18.0 * static_cast<double>(named.size()) + 8.0};
  const bool right = corner == Corner::kTopRight || corner == Corner::kBottomRight;
  const bool top = corner == Corner::kTopRight || corner == Corner::kTopLeft;
  b.x0 = right ? f.right - b.w - 8.0 : f.left + 8.0;
  b.y0 = top ? f.top + 8.0 : f.bottom - b.h - 8.0;
  return b;
}

void draw_plot_legend(cairo_t* cr, const Frame& f, const std::vector<LegendLine>& lines,
                      Corner corner = Corner::kTopRight) {
  const std::vector<LegendLine> named = named_lines(lines);
  if (named.empty()) return;
  const LegendBox b = legend_box(cr, f, named, corner);
  cairo_rectangle(cr, b.x0, b.y0, b.w, b.h);
  detail::set_color(cr, rgb(255, 255, 255, 0.85));
  cairo_fill_preserve(cr);
  detail::set_color(cr, rgb(150, 150, 150));
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < named.size(); ++i) {
    const double y = b.y0 + 16.0 + 18.0 * static_cast<double>(i);
    detail::set_color(cr, named[i].color);
    if (named[i].box) {
      cairo_rectangle(cr, b.x0 + 6.0, y - 9.0, 20.0, 10.0);
      cairo_fill(cr);
    } else {
      cairo_set_line_width(cr, 2.0);
      cairo_move_to(cr, b.x0 + 6.0, y - 4.0);
      cairo_line_to(cr, b.x0 + 26.0, y - 4.0);
      cairo_stroke(cr);
    }
    detail::set_color(cr, rgb(0, 0, 0));
    detail::draw_text(cr, named[i].name, b.x0 + 32.0, y, Align::kLeft);
  }
}

double error_at(const std::vector<double>& errors, std::size_t i) {
  return errors.empty() ? 0.0 : std::abs(errors[i]);
}

/// How much of the line plot's data would lie under the legend in that corner: points sampled
/// every few pixels along each series' segments and error bars.
std::size_t data_under(const LegendBox& b, const Frame& f, const std::vector<Series>& series) {
  std::size_t count = 0;
  const auto sample = [&](double x0, double y0, double x1, double y1) {
    const int steps = 1 + static_cast<int>(std::hypot(x1 - x0, y1 - y0) / 3.0);
    for (int k = 0; k <= steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      count += b.contains(x0 + t * (x1 - x0), y0 + t * (y1 - y0));
    }
  };
  for (const Series& s : series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const double x = f.px(s.x[i]);
      sample(x, f.py(s.y[i] - error_at(s.y_error, i)), x, f.py(s.y[i] + error_at(s.y_error, i)));
      if (i > 0) sample(f.px(s.x[i - 1]), f.py(s.y[i - 1]), x, f.py(s.y[i]));
    }
  }
  return count;
}

/// The corner whose legend covers the least data; the top right on a tie.
Corner legend_corner(cairo_t* cr, const Frame& f, const std::vector<LegendLine>& lines,
                     const std::vector<Series>& series) {
  const std::vector<LegendLine> named = named_lines(lines);
  if (named.empty()) return Corner::kTopRight;
  Corner best = Corner::kTopRight;
  std::size_t best_count = std::numeric_limits<std::size_t>::max();
  for (const Corner c :
       {Corner::kTopRight, Corner::kTopLeft, Corner::kBottomRight, Corner::kBottomLeft}) {
    const std::size_t n = data_under(legend_box(cr, f, named, c), f, series);
    if (n < best_count) {
      best = c;
      best_count = n;
    }
  }
  return best;
}

void check_series(const Series& s) {
  if (s.x.size() != s.y.size() || (!s.y_error.empty() && s.y_error.size() != s.y.size())) {
    throw std::invalid_argument("render_plot: series '" + s.name + "' has inconsistent lengths");
  }
}

void check_bars(const BarPlot& plot) {
  for (const BarSeries& s : plot.series) {
    if (s.values.size() != plot.categories.size() ||
        (!s.errors.empty() && s.errors.size() != s.values.size())) {
      throw std::invalid_argument("render_plot: bar series '" + s.name +
                                  "' does not have one value (and error) per category");
    }
  }
}

void draw_series(cairo_t* cr, const Frame& f, const Series& s, const Color& color) {
  detail::set_color(cr, color);
  cairo_set_line_width(cr, 1.2);
  for (std::size_t i = 0; i < s.y_error.size(); ++i) {
    draw_error_bar(cr, f.px(s.x[i]), f.py(s.y[i] - error_at(s.y_error, i)),
                   f.py(s.y[i] + error_at(s.y_error, i)), kCapPx);
  }
  if (s.line && !s.x.empty()) {
    cairo_set_line_width(cr, 2.0);
    cairo_move_to(cr, f.px(s.x[0]), f.py(s.y[0]));
    for (std::size_t i = 1; i < s.x.size(); ++i) cairo_line_to(cr, f.px(s.x[i]), f.py(s.y[i]));
    cairo_stroke(cr);
  }
  if (s.markers) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      detail::draw_marker(cr, Marker::kCircle, f.px(s.x[i]), f.py(s.y[i]), 6.0, color);
    }
  }
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int max_ticks) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi || max_ticks < 1) {
    throw std::invalid_argument("nice_ticks: needs finite lo <= hi and max_ticks >= 1");
  }
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(lo))) {
    const double pad = std::max(std::abs(lo) * 0.1, 0.5);
    lo -= pad;
    hi += pad;
  }
  double power = std::pow(10.0, std::floor(std::log10((hi - lo) / max_ticks)));
  for (int guard = 0; guard < 8; ++guard, power *= 10.0) {
    for (const double mantissa : {1.0, 2.0, 5.0}) {
      const double step = mantissa * power;
      const double first = std::floor(lo / step + 1e-9);
      const double last = std::ceil(hi / step - 1e-9);
      if (last - first > max_ticks) continue;
      std::vector<double> ticks;
      for (double k = first; k <= last; k += 1.0) {
        ticks.push_back(std::abs(k) < 0.5 ? 0.0 : k * step);
      }
      return ticks;
    }
  }
  return {lo, hi};
}

std::string tick_label(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(std::abs(step)) - 1e-9)));
  if (std::abs(value) < std::abs(step) * 1e-9) value = 0.0;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

void render_plot(const LinePlot& plot,
                 const std::filesystem::path& path,
                 const PlotOptions& options) {
  Range x;
  Range y;
  for (const Series& s : plot.series) {
    check_series(s);
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      x.extend(s.x[i]);
      y.extend(s.y[i] - error_at(s.y_error, i));
      y.extend(s.y[i] + error_at(s.y_error, i));
    }
  }
  if (plot.x_range) x = {plot.x_range->first, plot.x_range->second};
  if (plot.y_range) y = {plot.y_range->first, plot.y_range->second};
  const Frame f = make_frame(options, x, y, true);
  std::vector<LegendLine> legend;
  detail::draw_to_file(path, options.width_px, options.height_px, [&](cairo_t* cr) {
    draw_axes(cr, f, plot.title, plot.x_label, plot.y_label);
    cairo_save(cr);
    // Clipped to the plot area, widened by an error bar's cap so that the caps of the first
    // and last points are whole.
    cairo_rectangle(cr, f.left - kCapPx, f.top, f.right - f.left + 2.0 * kCapPx, f.bottom - f.top);
    cairo_clip(cr);
    for (std::size_t k = 0; k < plot.series.size(); ++k) {
      const Color color = plot.series[k].color.value_or(palette_color(k));
      draw_series(cr, f, plot.series[k], color);
      legend.push_back({plot.series[k].name, color});
    }
    cairo_restore(cr);
    draw_plot_legend(cr, f, legend, legend_corner(cr, f, legend, plot.series));
  });
}

/// The bar plot's value range grown at the top so that the legend (in the top right corner)
/// sits above the highest bar or error bar instead of over it.
Range with_room_for_legend(Range y, const BarPlot& plot, const PlotOptions& options) {
  const auto named = std::count_if(plot.series.begin(), plot.series.end(),
                                   [](const BarSeries& s) { return !s.name.empty(); });
  if (named == 0) return y;
  const Frame f = make_frame(options, y, y, false);
  const double height_px = f.bottom - f.top;
  const double legend_px = 18.0 * static_cast<double>(named) + 8.0 + 16.0;
  if (height_px < 2.0 * legend_px) return y;  // too small a plot: keep the data's range
  const double free_px = (f.y_hi - y.hi) / (f.y_hi - f.y_lo) * height_px;
  if (free_px >= legend_px) return y;
  y.extend(f.y_lo + (y.hi - f.y_lo) * height_px / (height_px - legend_px));
  return y;
}

void render_plot(const BarPlot& plot,
                 const std::filesystem::path& path,
                 const PlotOptions& options) {
  check_bars(plot);
  Range y{0.0, 0.0};
  for (const BarSeries& s : plot.series) {
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      y.extend(s.values[i] + error_at(s.errors, i));
      y.extend(s.values[i] - error_at(s.errors, i));
    }
  }
  y = plot.y_range ? Range{plot.y_range->first, plot.y_range->second}
                   : with_room_for_legend(y, plot, options);
  const double n_cat = static_cast<double>(std::max<std::size_t>(plot.categories.size(), 1));
  const Frame f = make_frame(options, y, y, false);
  Frame frame = f;
  frame.x_lo = -0.5;
  frame.x_hi = n_cat - 0.5;
  const double n_series = static_cast<double>(std::max<std::size_t>(plot.series.size(), 1));
  const double bar_w = 0.8 / n_series;
  std::vector<LegendLine> legend;
  detail::draw_to_file(path, options.width_px, options.height_px, [&](cairo_t* cr) {
    draw_axes(cr, frame, plot.title, plot.x_label, plot.y_label);
    detail::use_font(cr, kFontPx);
    detail::set_color(cr, rgb(0, 0, 0));
    for (std::size_t c = 0; c < plot.categories.size(); ++c) {
      detail::draw_text(cr, plot.categories[c], frame.px(static_cast<double>(c)),
                        frame.bottom + 18.0, Align::kCenter);
    }
    for (std::size_t k = 0; k < plot.series.size(); ++k) {
      const BarSeries& s = plot.series[k];
      const Color color = s.color.value_or(palette_color(k));
      legend.push_back({s.name, color, true});
      for (std::size_t c = 0; c < s.values.size(); ++c) {
        const double x0 = static_cast<double>(c) - 0.4 + bar_w * static_cast<double>(k);
        const double base = std::clamp(0.0, frame.y_lo, frame.y_hi);
        detail::set_color(cr, color);
        cairo_rectangle(cr, frame.px(x0), frame.py(std::max(base, s.values[c])),
                        frame.px(x0 + bar_w) - frame.px(x0),
                        std::abs(frame.py(s.values[c]) - frame.py(base)));
        cairo_fill(cr);
        if (s.errors.empty()) continue;
        detail::set_color(cr, rgb(0, 0, 0));
        cairo_set_line_width(cr, 1.2);
        draw_error_bar(cr, frame.px(x0 + bar_w / 2.0),
                       frame.py(s.values[c] - error_at(s.errors, c)),
                       frame.py(s.values[c] + error_at(s.errors, c)), 4.0);
      }
    }
    draw_plot_legend(cr, frame, legend);
  });
}

}  // namespace rfidslam::viz
