// Rendering a MapScene to PNG or SVG with Cairo: auto-fit to the content with margins, the
// pixel size chosen from a requested maximum width (and height), a scale bar in metres and a
// legend below the map.
#pragma once

#include <filesystem>
#include <limits>

#include "rfidslam/viz/map_scene.hpp"

namespace rfidslam::viz {

struct MapRenderOptions {
  int max_width_px = 1000;   ///< the image is exactly this wide unless max_height_px binds
  int max_height_px = 1000;  ///< bound on the map area's height (the legend comes below)
  int margin_px = 20;
  bool scale_bar = true;
  bool legend = true;
  bool labels = true;  ///< point labels
};

/// Axis-aligned bounds in world coordinates [m].
struct Bounds {
  Vec2 min = Vec2::Constant(std::numeric_limits<double>::infinity());
  Vec2 max = Vec2::Constant(-std::numeric_limits<double>::infinity());
  void extend(const Vec2& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  bool empty() const { return !(min.x() <= max.x() && min.y() <= max.y()); }
};

/// Bounds of everything the scene shows (covariance ellipses included).
Bounds scene_bounds(const MapScene& scene);

/// Where the map goes in the image: the title (if any) on top, the map, then a footer with
/// the scale bar and the legend.
struct MapLayout {
  Bounds bounds;  ///< world area shown (the content, at least 1 m wide and high)
  double px_per_m = 1.0;
  int map_left_px = 0;
  int map_top_px = 0;
  int map_width_px = 0;
  int map_height_px = 0;
  int footer_height_px = 0;
  int width_px = 0;
  int height_px = 0;
  /// Image pixel coordinates (x right, y down) of a world point.
  Vec2 to_pixel(const Vec2& p) const {
    return {map_left_px + (p.x() - bounds.min.x()) * px_per_m,
            map_top_px + (bounds.max.y() - p.y()) * px_per_m};
  }
};

/// The layout render_map uses for this scene and these options.
MapLayout layout_map(const MapScene& scene, const MapRenderOptions& options = {});

/// The scale bar length [m]: 1, 2 or 5 times a power of ten, at most a fifth of the width.
double scale_bar_length_m(double width_m);

/// Draws the scene into a .png or .svg file, atomically. Throws IoError on a write failure or
/// an unknown extension. The same scene gives byte-identical SVG.
void render_map(const MapScene& scene,
                const std::filesystem::path& path,
                const MapRenderOptions& options = {});

}  // namespace rfidslam::viz
