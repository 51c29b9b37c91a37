#include "rfidslam/eval/alignment.hpp"

#include <cmath>
#include <stdexcept>

namespace rfidslam::eval {
namespace {

Vec2 centroid(std::span<const Vec2> points) {
  Vec2 sum = Vec2::Zero();
  for (const Vec2& p : points) sum += p;
  return sum / static_cast<double>(points.size());
}

}  // namespace

Pose2 align_rigid(std::span<const Vec2> estimate, std::span<const Vec2> truth) {
  if (estimate.empty() || estimate.size() != truth.size()) {
    throw std::invalid_argument("align_rigid: needs equally many (and at least one) points");
  }
  const Vec2 mean_e = centroid(estimate);
  const Vec2 mean_t = centroid(truth);
  // The rotation maximises sum_i t_i'^T R e_i' over centred points (Horn 1987): with
  // R = [c -s; s c] that is c * sum(dot) + s * sum(cross), maximal at atan2(cross, dot).
  double dot = 0.0;
  double cross = 0.0;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const Vec2 e = estimate[i] - mean_e;
    const Vec2 t = truth[i] - mean_t;
    dot += e.dot(t);
    cross += e.x() * t.y() - e.y() * t.x();
  }
  const double yaw = std::atan2(cross, dot);
  const Pose2 rotation(0.0, 0.0, yaw);
  return {mean_t - rotation.act(mean_e), yaw};
}

}  // namespace rfidslam::eval
