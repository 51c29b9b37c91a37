// Experiment figures: line plots of x-y series (optionally with error bars) and grouped bar
// plots with error bars, with axes, ticks, labels and a legend, written as PNG or SVG.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rfidslam/viz/color.hpp"

namespace rfidslam::viz {

/// One x-y series. y_error is empty or holds one half-length of the error bar per point.
struct Series {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;
  std::vector<double> y_error;
  std::optional<Color> color;  ///< palette colour of the series' index when unset
  bool line = true;
  bool markers = true;
};

struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
  std::optional<std::pair<double, double>> x_range;  ///< from the data when unset
  std::optional<std::pair<double, double>> y_range;
};

/// One bar per category; errors is empty or holds one half-length per category.
struct BarSeries {
  std::string name;
  std::vector<double> values;
  std::vector<double> errors;
  std::optional<Color> color;
};

struct BarPlot {
  std::string title;
  std::string y_label;
  std::vector<std::string> categories;
  std::vector<BarSeries> series;                     ///< grouped side by side within each category
  std::optional<std::pair<double, double>> y_range;  ///< from 0 and the data when unset
  std::string x_label;                               ///< under the category names
};

struct PlotOptions {
  int width_px = 640;
  int height_px = 420;
};

/// Tick positions: multiples of 1, 2 or 5 times a power of ten covering [lo, hi], at most
/// max_ticks + 1 of them. Throws std::invalid_argument for non-finite input or lo > hi.
std::vector<double> nice_ticks(double lo, double hi, int max_ticks = 6);

/// A tick label with as few decimals as the tick step needs.
std::string tick_label(double value, double step);

/// Draws into a .png or .svg file atomically. Throws std::invalid_argument for inconsistent
/// series lengths, IoError on a write failure or an unknown extension.
void render_plot(const LinePlot& plot,
                 const std::filesystem::path& path,
                 const PlotOptions& options = {});
void render_plot(const BarPlot& plot,
                 const std::filesystem::path& path,
                 const PlotOptions& options = {});

}  // namespace rfidslam::viz
