#include "rfidslam/graph/synthetic.hpp"

#include <cmath>

namespace rfidslam::graph {
namespace {

// Lane layout shared by both generators: index k -> (column, row) on a boustrophedon path.
struct Lanes {
  std::size_t width = 1;
  std::size_t row(std::size_t k) const { return k / width; }
  std::size_t column(std::size_t k) const {
    const std::size_t c = k % width;
    return row(k) % 2 == 0 ? c : width - 1 - c;
  }
  // The index in the previous row at the same column, if any.
  bool below(std::size_t k, std::size_t* j) const {
    if (row(k) == 0) return false;
    const std::size_t r = row(k) - 1;
    const std::size_t c = column(k);
    *j = r * width + (r % 2 == 0 ? c : width - 1 - c);
    return true;
  }
};

Lanes lanes_for(std::size_t n) {
  return {std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(std::sqrt(double(n)))))};
}

Info3 pose_information(const GridWorldConfig& c) {
  return Vec3(1.0 / (c.sigma_xy_m * c.sigma_xy_m), 1.0 / (c.sigma_xy_m * c.sigma_xy_m),
              1.0 / (c.sigma_yaw_rad * c.sigma_yaw_rad))
      .asDiagonal();
}

}  // namespace

SyntheticGraph make_grid_world(const GridWorldConfig& config, std::mt19937_64& rng) {
  const Lanes lanes = lanes_for(config.poses);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  SyntheticGraph out;
  for (std::size_t k = 0; k < config.poses; ++k) {
    const double yaw = lanes.row(k) % 2 == 0 ? 0.0 : kPi;
    out.truth.emplace_back(config.step_m * double(lanes.column(k)),
                           config.step_m * double(lanes.row(k)), yaw);
  }
  auto noisy_between = [&](std::size_t i, std::size_t j) {
    const Pose2 z = out.truth[i].between(out.truth[j]);
    return Pose2(z.x() + config.sigma_xy_m * noise(rng), z.y() + config.sigma_xy_m * noise(rng),
                 z.yaw() + config.sigma_yaw_rad * noise(rng));
  };
  const Info3 info = pose_information(config);
  Pose2 estimate = out.truth.empty() ? Pose2() : out.truth.front();
  std::vector<PoseEdge> edges;
  for (std::size_t k = 0; k < config.poses; ++k) {
    if (k > 0) {
      const Pose2 z = noisy_between(k - 1, k);
      estimate = estimate * z;
      edges.push_back({VertexId{std::int64_t(k - 1)}, VertexId{std::int64_t(k)}, z, info});
    }
    out.graph.add_pose({VertexId{std::int64_t(k)}, estimate});
    std::size_t j = 0;
    if (lanes.below(k, &j) && j + 1 != k && uniform(rng) < config.loop_probability) {
      edges.push_back({VertexId{std::int64_t(j)}, VertexId{std::int64_t(k)}, noisy_between(j, k),
                       info});
    }
  }
  for (const PoseEdge& e : edges) out.graph.add_edge(e);
  return out;
}

SyntheticGraph make_tag_grid(const TagGridConfig& config, std::mt19937_64& rng) {
  const Lanes lanes = lanes_for(config.tags);
  std::normal_distribution<double> noise(0.0, config.sigma_m);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  SyntheticGraph out;
  for (std::size_t k = 0; k < config.tags; ++k) {
    out.truth_points.emplace_back(config.spacing_m * double(lanes.column(k)),
                                  config.spacing_m * double(lanes.row(k)));
  }
  const Info2 info = Info2::Identity() / (config.sigma_m * config.sigma_m);
  auto noisy_displacement = [&](std::size_t i, std::size_t j) {
    return Vec2(out.truth_points[j] - out.truth_points[i] + Vec2(noise(rng), noise(rng)));
  };
  Vec2 estimate = out.truth_points.empty() ? Vec2::Zero() : out.truth_points.front();
  std::vector<PointEdge> edges;
  for (std::size_t k = 0; k < config.tags; ++k) {
    if (k > 0) {
      const Vec2 z = noisy_displacement(k - 1, k);
      estimate += z;
      edges.push_back({VertexId{std::int64_t(k - 1)}, VertexId{std::int64_t(k)}, z, info});
    }
    out.graph.add_point({VertexId{std::int64_t(k)}, estimate});
    std::size_t j = 0;
    if (lanes.below(k, &j) && j + 1 != k && uniform(rng) < config.loop_probability) {
      edges.push_back({VertexId{std::int64_t(j)}, VertexId{std::int64_t(k)},
                       noisy_displacement(j, k), info});
    }
  }
  for (const PointEdge& e : edges) out.graph.add_edge(e);
  return out;
}

}  // namespace rfidslam::graph
