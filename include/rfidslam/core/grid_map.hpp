// GridMap<T>: a 2D grid of cells over the plane (square cells, row-major, origin at the
// lower-left corner of cell (0, 0)); MapLimits converts between world points and cells.
// Used for world occupancy, occupancy mapping, likelihood fields and exploration grids.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <vector>

#include "rfidslam/core/types.hpp"

namespace rfidslam {

/// A cell index: column x (along +x) and row y (along +y).
struct CellIndex {
  int x = 0;
  int y = 0;
  bool operator==(const CellIndex&) const = default;
};

/// Geometry of a grid: resolution, origin of cell (0, 0)'s lower-left corner, size in cells.
class MapLimits {
 public:
  MapLimits() = default;
  /// Throws std::invalid_argument for a non-positive resolution or negative size.
  MapLimits(double resolution_m, const Vec2& origin_m, int width, int height)
      : resolution_m_(resolution_m), origin_m_(origin_m), width_(width), height_(height) {
    if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
      throw std::invalid_argument("MapLimits: resolution must be positive and finite");
    }
    if (width < 0 || height < 0) throw std::invalid_argument("MapLimits: negative size");
  }

  double resolution_m() const { return resolution_m_; }
  const Vec2& origin_m() const { return origin_m_; }
  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t cell_count() const {
    return static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  }

  /// The cell containing world point p (may lie outside the grid).
  CellIndex cell_of(const Vec2& p) const {
    return {static_cast<int>(std::floor((p.x() - origin_m_.x()) / resolution_m_)),
            static_cast<int>(std::floor((p.y() - origin_m_.y()) / resolution_m_))};
  }
  /// The world point at the centre of a cell.
  Vec2 center_of(const CellIndex& c) const {
    return origin_m_ + resolution_m_ * Vec2(c.x + 0.5, c.y + 0.5);
  }
  /// The world point at the lower-left corner of a cell.
  Vec2 corner_of(const CellIndex& c) const {
    return origin_m_ + resolution_m_ * Vec2(c.x, c.y);
  }
  bool contains(const CellIndex& c) const {
    return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_;
  }
  std::size_t linear(const CellIndex& c) const {
    return static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(c.x);
  }
  CellIndex unlinear(std::size_t i) const {
    return {static_cast<int>(i % static_cast<std::size_t>(width_)),
            static_cast<int>(i / static_cast<std::size_t>(width_))};
  }
  double width_m() const { return width_ * resolution_m_; }
  double height_m() const { return height_ * resolution_m_; }

 private:
  double resolution_m_ = 0.05;
  Vec2 origin_m_ = Vec2::Zero();
  int width_ = 0;
  int height_ = 0;
};

/// A grid of T over MapLimits; every cell starts at `fill`.
template <typename T>
class GridMap {
 public:
  GridMap() = default;
  GridMap(const MapLimits& limits, const T& fill)
      : limits_(limits), cells_(limits.cell_count(), fill) {}

  const MapLimits& limits() const { return limits_; }
  int width() const { return limits_.width(); }
  int height() const { return limits_.height(); }

  const T& at(const CellIndex& c) const { return cells_[limits_.linear(c)]; }
  T& at(const CellIndex& c) { return cells_[limits_.linear(c)]; }
  /// The cell's value, or nullopt outside the grid.
  std::optional<T> get(const CellIndex& c) const {
    if (!limits_.contains(c)) return std::nullopt;
    return at(c);
  }
  const std::vector<T>& data() const { return cells_; }
  std::vector<T>& data() { return cells_; }

 private:
  MapLimits limits_;
  std::vector<T> cells_;
};

}  // namespace rfidslam
