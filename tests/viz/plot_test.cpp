#include "rfidslam/viz/plot.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <random>
#include <stdexcept>

#include "viz_test_support.hpp"

namespace rfidslam::viz {
namespace {

using testing::PngImage;
using testing::read_file;
using testing::TempDir;

bool is_nice_step(double step) {
  const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
  return std::abs(mantissa - 1.0) < 1e-6 || std::abs(mantissa - 2.0) < 1e-6 ||
         std::abs(mantissa - 5.0) < 1e-6;
}

TEST(NiceTicks, KnownRanges) {
  EXPECT_EQ(nice_ticks(0.0, 10.0, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  const std::vector<double> tenths = nice_ticks(0.3, 0.9, 6);
  ASSERT_EQ(tenths.size(), 7u);
  for (std::size_t i = 0; i < tenths.size(); ++i)
    EXPECT_NEAR(tenths[i], 0.3 + 0.1 * static_cast<double>(i), 1e-12);
  EXPECT_EQ(nice_ticks(-7.0, 12.0, 4), (std::vector<double>{-10, 0, 10, 20}));
  EXPECT_THROW(nice_ticks(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(nice_ticks(0.0, std::nan("")), std::invalid_argument);
}

// Property: ticks cover the range, are few enough and evenly spaced by a 1-2-5 step.
TEST(NiceTicks, CoverRangeWithFewNiceSteps) {
  std::mt19937_64 rng(51);
  std::uniform_real_distribution<double> exponent(-4.0, 5.0);
  std::uniform_real_distribution<double> offset(-3.0, 3.0);
  std::uniform_int_distribution<int> count(2, 10);
  for (int trial = 0; trial < 500; ++trial) {
    const double span = std::pow(10.0, exponent(rng));
    const double lo = offset(rng) * span;
    const double hi = lo + span;
    const int max_ticks = count(rng);
    const std::vector<double> ticks = nice_ticks(lo, hi, max_ticks);
    ASSERT_GE(ticks.size(), 2u);
    EXPECT_LE(ticks.size(), static_cast<std::size_t>(max_ticks) + 1);
    EXPECT_LE(ticks.front(), lo + 1e-9 * span);
    EXPECT_GE(ticks.back(), hi - 1e-9 * span);
    const double step = ticks[1] - ticks[0];
    EXPECT_TRUE(is_nice_step(step)) << step;
    for (std::size_t i = 1; i < ticks.size(); ++i) {
      EXPECT_NEAR(ticks[i] - ticks[i - 1], step, 1e-9 * step);
    }
  }
}

TEST(TickLabel, UsesDecimalsOfTheStep) {
  EXPECT_EQ(tick_label(2.0, 1.0), "2");
  EXPECT_EQ(tick_label(0.5, 0.5), "0.5");
  EXPECT_EQ(tick_label(0.25, 0.05), "0.25");
  EXPECT_EQ(tick_label(-1e-17, 0.1), "0.0");
  EXPECT_EQ(tick_label(2000.0, 500.0), "2000");
}

LinePlot noise_plot() {
  LinePlot plot{"ATE vs noise", "odometry noise [%]", "error [m]", {}, {}, {}};
  plot.series.push_back({"RFID SLAM",
                         {1, 2, 3, 4, 5},
                         {0.2, 0.3, 0.35, 0.5, 0.6},
                         {0.05, 0.05, 0.1, 0.1, 0.1},
                         rgb(31, 119, 180)});
  plot.series.push_back({"odometry", {1, 2, 3, 4, 5}, {0.5, 1.1, 1.9, 2.4, 3.2}, {}, std::nullopt});
  return plot;
}

TEST(RenderPlot, LinePlotDrawsSeriesColours) {
  const TempDir dir;
  render_plot(noise_plot(), dir / "plot.png", {.width_px = 500, .height_px = 300});
  const PngImage image(dir / "plot.png");
  EXPECT_EQ(image.width(), 500);
  EXPECT_EQ(image.height(), 300);
  EXPECT_GT(image.count({31, 119, 180}), 100u);
  EXPECT_GT(image.count(to_rgb8(palette_color(1))), 100u);  // second series: palette colour
}

TEST(RenderPlot, BarPlotWithErrorBarsAndDeterministicSvg) {
  const TempDir dir;
  BarPlot bars{"Exploration score", "area / distance [m]", {"1", "2", "3"}, {}, {}, "robots"};
  bars.series.push_back({"no comm.", {1.0, 1.2, 1.3}, {0.1, 0.1, 0.2}, rgb(200, 0, 0)});
  bars.series.push_back({"RFID", {1.0, 1.6, 1.9}, {0.1, 0.2, 0.2}, rgb(0, 0, 200)});
  render_plot(bars, dir / "bars.png");
  const PngImage image(dir / "bars.png");
  EXPECT_GT(image.count({200, 0, 0}), 500u);
  EXPECT_GT(image.count({0, 0, 200}), 500u);
  render_plot(bars, dir / "a.svg");
  render_plot(bars, dir / "b.svg");
  EXPECT_EQ(read_file(dir / "a.svg"), read_file(dir / "b.svg"));
}

TEST(RenderPlot, TheLegendDoesNotCoverTheBars) {
  const TempDir dir;
  // The tallest bar is the last one, under the legend's corner.
  BarPlot bars{"", "", {"1", "2", "3"}, {}, {}, ""};
  bars.series.push_back({"a", {1.0, 1.5, 2.0}, {}, rgb(0, 0, 200)});
  bars.series.push_back({"b", {1.0, 1.5, 2.4}, {0.1, 0.1, 0.1}, rgb(0, 0, 200)});
  render_plot(bars, dir / "bars.png");
  const PngImage image(dir / "bars.png");
  // The legend's white box (alpha 0.85) over a bar of (0, 0, 200) shows as about (217, 217, 247).
  std::size_t covered = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const Rgb8 c = image.at(x, y);
      covered += std::abs(c.r - 217) <= 2 && std::abs(c.g - 217) <= 2 && std::abs(c.b - 247) <= 2;
    }
  }
  EXPECT_EQ(covered, 0u);
}

// Pixels of exactly (0, 0, 200) in one quarter of the image.
std::size_t blue_pixels(const PngImage& image, bool left, bool top) {
  std::size_t n = 0;
  const int w = image.width() / 2, h = image.height() / 2;
  for (int y = top ? 0 : h; y < (top ? h : image.height()); ++y) {
    for (int x = left ? 0 : w; x < (left ? w : image.width()); ++x) {
      const Rgb8 c = image.at(x, y);
      n += c.r == 0 && c.g == 0 && c.b == 200;
    }
  }
  return n;
}

TEST(RenderPlot, TheLineLegendMovesToTheCornerWithoutData) {
  const TempDir dir;
  // A band of (0, 0, 200) lines rising into the top right corner, where the legend used to
  // sit: the top left quarter holds no data, so the (0, 0, 200) found there is the legend's
  // line sample.
  LinePlot plot{"", "", "", {}, {}, {}};
  for (int k = 0; k < 8; ++k) {
    const double down = 0.02 * k;
    plot.series.push_back({k == 0 ? "rising" : "", {0, 1, 2, 3, 4},
                           {0.0, 0.5 - down, 1.0 - down, 2.5 - down, 4.0 - down}, {}, rgb(0, 0, 200)});
  }
  plot.y_range = {{0.0, 4.0}};
  render_plot(plot, dir / "p.png");
  EXPECT_GT(blue_pixels(PngImage(dir / "p.png"), true, true), 20u);
  // Falling: the legend stays in the empty top right.
  for (Series& s : plot.series) std::reverse(s.y.begin(), s.y.end());
  render_plot(plot, dir / "q.png");
  EXPECT_GT(blue_pixels(PngImage(dir / "q.png"), false, true), 20u);
}

TEST(RenderPlot, RejectsInconsistentSeries) {
  const TempDir dir;
  LinePlot plot = noise_plot();
  plot.series[0].y.pop_back();
  EXPECT_THROW(render_plot(plot, dir / "p.png"), std::invalid_argument);
  BarPlot bars{"", "", {"a", "b"}, {{"s", {1.0}, {}, std::nullopt}}, {}, ""};
  EXPECT_THROW(render_plot(bars, dir / "b.png"), std::invalid_argument);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace rfidslam::viz
