// Uniform bucket grid over points.
#include "rfidslam/sim/tag_index.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rfidslam::sim {

TagIndex::TagIndex(const Vec2& min, const Vec2& max, double bucket_m) : min_(min) {
  if (!(bucket_m > 0.0)) throw std::invalid_argument("TagIndex: bucket size must be positive");
  if (!(max.x() >= min.x()) || !(max.y() >= min.y())) {
    throw std::invalid_argument("TagIndex: max must not be below min");
  }
  inverse_bucket_ = 1.0 / bucket_m;
  nx_ = std::max(1, static_cast<int>(std::ceil((max.x() - min.x()) * inverse_bucket_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((max.y() - min.y()) * inverse_bucket_)));
  buckets_.resize(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_));
}

int TagIndex::bucket_x(double x) const {
  return std::clamp(static_cast<int>(std::floor((x - min_.x()) * inverse_bucket_)), 0, nx_ - 1);
}
int TagIndex::bucket_y(double y) const {
  return std::clamp(static_cast<int>(std::floor((y - min_.y()) * inverse_bucket_)), 0, ny_ - 1);
}

std::uint32_t TagIndex::insert(const Vec2& p) {
  const auto index = static_cast<std::uint32_t>(points_.size());
  points_.push_back(p);
  const auto bucket = static_cast<std::size_t>(bucket_y(p.y())) * static_cast<std::size_t>(nx_) +
                      static_cast<std::size_t>(bucket_x(p.x()));
  buckets_[bucket].push_back(index);
  return index;
}

std::vector<std::uint32_t> TagIndex::within(const Vec2& p, double radius_m) const {
  std::vector<std::uint32_t> out;
  within(p, radius_m, out);
  return out;
}

void TagIndex::within(const Vec2& p, double radius_m, std::vector<std::uint32_t>& out) const {
  out.clear();
  const double r2 = radius_m * radius_m;
  const int x0 = bucket_x(p.x() - radius_m);
  const int x1 = bucket_x(p.x() + radius_m);
  const int y0 = bucket_y(p.y() - radius_m);
  const int y1 = bucket_y(p.y() + radius_m);
  for (int by = y0; by <= y1; ++by) {
    for (int bx = x0; bx <= x1; ++bx) {
      const auto bucket = static_cast<std::size_t>(by) * static_cast<std::size_t>(nx_) +
                          static_cast<std::size_t>(bx);
      for (const std::uint32_t i : buckets_[bucket]) {
        if ((points_[i] - p).squaredNorm() <= r2) out.push_back(i);
      }
    }
  }
  std::sort(out.begin(), out.end());
}

}  // namespace rfidslam::sim
