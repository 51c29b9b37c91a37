// TagIndex: a uniform bucket grid over points (tags), answering "which points lie within r of
// p" in time proportional to the points nearby, so that sensor cost does not grow with the
// number of tags in the world.
#pragma once

#include <cstdint>
#include <vector>

#include "rfidslam/core/types.hpp"

namespace rfidslam::sim {

class TagIndex {
 public:
  /// Buckets of bucket_m over [min, max]; points outside are kept in the border buckets.
  /// Throws std::invalid_argument for a non-positive bucket size or an empty box.
  TagIndex(const Vec2& min, const Vec2& max, double bucket_m);

  /// Adds a point; returns its index (0, 1, 2, ... in insertion order).
  std::uint32_t insert(const Vec2& p);
  /// Indices of the points within radius_m of p (inclusive), ascending.
  std::vector<std::uint32_t> within(const Vec2& p, double radius_m) const;
  /// Same, written into `out` (cleared first) to avoid allocations in loops.
  void within(const Vec2& p, double radius_m, std::vector<std::uint32_t>& out) const;

  std::size_t size() const { return points_.size(); }
  const Vec2& point(std::uint32_t i) const { return points_[i]; }

 private:
  int bucket_x(double x) const;
  int bucket_y(double y) const;
  Vec2 min_;
  double inverse_bucket_;
  int nx_;
  int ny_;
  std::vector<std::vector<std::uint32_t>> buckets_;
  std::vector<Vec2> points_;
};

}  // namespace rfidslam::sim
