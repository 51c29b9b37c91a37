// Synthetic warehouse UHF runs for tests and benchmarks (see synthetic.hpp).
#include "rfidslam/fingerprints/synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "rfidslam/core/random.hpp"

namespace rfidslam::fingerprints {
namespace {

constexpr double kShelfRangeFactor = 0.5;  // each shelf between antenna and tag halves the range

/// Tags bucketed on a square grid for range queries.
struct TagGrid {
  double cell_m = 1.0;
  double x0 = 0.0;
  double y0 = 0.0;
  int nx = 0;
  int ny = 0;
  std::vector<std::vector<std::uint32_t>> cells;

  std::vector<std::uint32_t>* at(int ix, int iy) {
    if (ix < 0 || iy < 0 || ix >= nx || iy >= ny) return nullptr;
    return &cells[std::size_t(iy) * std::size_t(nx) + std::size_t(ix)];
  }
  const std::vector<std::uint32_t>* at(int ix, int iy) const {
    if (ix < 0 || iy < 0 || ix >= nx || iy >= ny) return nullptr;
    return &cells[std::size_t(iy) * std::size_t(nx) + std::size_t(ix)];
  }
};

struct Warehouse {
  std::vector<Vec2> tags;
  std::vector<double> shelf_y;
  TagGrid grid;
};

Warehouse make_warehouse(const SyntheticConfig& c, Rng& rng) {
  Warehouse w;
  for (int k = -1; k < c.aisles; ++k) w.shelf_y.push_back((k + 0.5) * c.aisle_spacing_m);
  std::uniform_int_distribution<std::size_t> shelf(0, w.shelf_y.size() - 1);
  std::uniform_real_distribution<double> x(0.0, c.aisle_length_m);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  for (std::size_t t = 0; t < c.tags; ++t) w.tags.emplace_back(x(rng), w.shelf_y[shelf(rng)] + jitter(rng));
  TagGrid& g = w.grid;
  g.cell_m = c.range_m * 1.5;
  g.x0 = -g.cell_m;
  g.y0 = w.shelf_y.front() - g.cell_m;
  g.nx = int((c.aisle_length_m + 2 * g.cell_m) / g.cell_m) + 1;
  g.ny = int((w.shelf_y.back() - w.shelf_y.front() + 2 * g.cell_m) / g.cell_m) + 1;
  g.cells.resize(std::size_t(g.nx) * std::size_t(g.ny));
  for (std::size_t t = 0; t < w.tags.size(); ++t) {
    g.at(int((w.tags[t].x() - g.x0) / g.cell_m), int((w.tags[t].y() - g.y0) / g.cell_m))
        ->push_back(std::uint32_t(t));
  }
  return w;
}

/// Waypoints of a random route: along an aisle, then along an end corridor to a random aisle.
/// Each pass keeps a random lateral offset, so that revisits do not repeat poses exactly.
std::vector<Vec2> make_route(const SyntheticConfig& c, Rng& rng) {
  const double needed = double(c.inquiries) * c.inquiry_spacing_m + c.aisle_length_m;
  std::uniform_int_distribution<int> next_aisle(0, c.aisles - 1);
  std::uniform_real_distribution<double> offset(-c.lateral_jitter_m, c.lateral_jitter_m);
  double dy = offset(rng);
  std::vector<Vec2> route = {Vec2(offset(rng), dy)};
  int aisle = 0;
  bool at_start = true;
  double length = 0.0;
  while (length < needed) {
    const double x_end = (at_start ? c.aisle_length_m : 0.0) + offset(rng);
    route.emplace_back(x_end, aisle * c.aisle_spacing_m + dy);
    length += c.aisle_length_m;
    at_start = !at_start;
    const int b = next_aisle(rng);
    dy = offset(rng);
    route.emplace_back(x_end, b * c.aisle_spacing_m + dy);
    length += std::abs(b - aisle) * c.aisle_spacing_m;
    aisle = b;
  }
  return route;
}

/// Poses every `spacing` along the route, heading along the current segment.
std::vector<Pose2> sample_route(const std::vector<Vec2>& route, double spacing, std::size_t n) {
  std::vector<Pose2> poses;
  double carry = 0.0;  // distance into the current segment of the next sample
  for (std::size_t s = 0; s + 1 < route.size() && poses.size() < n; ++s) {
    const Vec2 d = route[s + 1] - route[s];
    const double len = d.norm();
    if (len == 0.0) continue;
    const double yaw = std::atan2(d.y(), d.x());
    for (; carry < len && poses.size() < n; carry += spacing) {
      poses.emplace_back(route[s] + d * (carry / len), yaw);
    }
    carry -= len;
  }
  return poses;
}

double hashed_gaussian(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  const std::uint64_t h1 = mix64(a ^ mix64(b ^ mix64(c)));
  const std::uint64_t h2 = mix64(h1 + 0x9e3779b97f4a7c15ull);
  const double u1 = (double(h1 >> 11) + 0.5) * 0x1.0p-53;
  const double u2 = double(h2 >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

int shelves_between(const Warehouse& w, double ya, double yt) {
  // (s > ya) != (s > yt) holds for the shelves in (min, max]: a range of the sorted shelf_y
  // (a loop over all shelves made the source quadratic-ish: 48 shelves at 10^6 inquiries).
  const auto begin = std::upper_bound(w.shelf_y.begin(), w.shelf_y.end(), std::min(ya, yt));
  const auto end = std::upper_bound(begin, w.shelf_y.end(), std::max(ya, yt));
  int n = 0;
  for (auto s = begin; s != end; ++s) {
    if (std::abs(*s - yt) >= 0.25) ++n;  // not the tag's own shelf
  }
  return n;
}

/// Detections of one antenna at one pose.
UhfAntennaReads read_antenna(const SyntheticConfig& c, const Warehouse& w, const Pose2& T_world_antenna,
                             std::uint32_t antenna, std::uint64_t place_seed, Rng& rng) {
  UhfAntennaReads reads{.antenna = antenna, .tags = {}};
  const Vec2 p = T_world_antenna.translation();
  const int cx = int((p.x() - w.grid.x0) / w.grid.cell_m);
  const int cy = int((p.y() - w.grid.y0) / w.grid.cell_m);
  const auto fx = std::uint64_t(std::int64_t(std::floor(p.x() / c.fading_cell_m)));
  const auto fy = std::uint64_t(std::int64_t(std::floor(p.y() / c.fading_cell_m)));
  const double reach = c.range_m * std::exp(3.0 * c.fading_sigma) + 5.0 * c.edge_m;
  for (int iy = cy - 1; iy <= cy + 1; ++iy) {
    for (int ix = cx - 1; ix <= cx + 1; ++ix) {
      const std::vector<std::uint32_t>* cell = w.grid.at(ix, iy);
      if (cell == nullptr) continue;
      for (const std::uint32_t t : *cell) {
        const Vec2 d = w.tags[t] - p;
        const double dist = d.norm();
        if (dist > reach) continue;
        const double bearing = wrap_angle(std::atan2(d.y(), d.x()) - T_world_antenna.yaw());
        double r = c.range_m * std::max(0.0, c.cardioid_a + (1.0 - c.cardioid_a) * std::cos(bearing));
        r *= std::pow(kShelfRangeFactor, shelves_between(w, p.y(), w.tags[t].y()));
        r *= std::exp(c.fading_sigma * hashed_gaussian(place_seed ^ (std::uint64_t(t) << 3 | antenna), fx, fy));
        const double prob = c.p_max / (1.0 + std::exp((dist - r) / c.edge_m));
        if (prob < 1e-4) continue;
        const double round_p = 1.0 - std::pow(1.0 - prob, 1.0 / c.rounds);
        const auto count = std::binomial_distribution<std::uint32_t>(std::uint32_t(c.rounds), round_p)(rng);
        if (count > 0) reads.tags.push_back({TagId{std::uint64_t(t) + 1}, count});
      }
    }
  }
  return reads;
}

/// Dead reckoning with a scale error, a heading drift and a random heading walk.
std::vector<Pose2> drift_odometry(const SyntheticConfig& c, const std::vector<Pose2>& truth,
                                  Rng& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Pose2> odo = {truth.front()};
  double yaw_error = 0.0;
  for (std::size_t k = 1; k < truth.size(); ++k) {
    const Pose2 delta = truth[k - 1].between(truth[k]);
    const double d = delta.translation().norm();
    yaw_error += c.odometry_yaw_drift_rad_per_m * d +
                 c.odometry_yaw_noise_rad_sqrt_m * std::sqrt(d) * normal(rng);
    const Pose2 noisy(delta.translation() * (1.0 + c.odometry_scale_error), delta.yaw());
    const Pose2 next = odo.back() * noisy;
    odo.emplace_back(next.translation(), truth[k].yaw() + yaw_error);
  }
  return odo;
}

}  // namespace

Run synthetic_uhf_run(const SyntheticConfig& c) {
  if (c.aisles < 1 || c.tags == 0 || c.inquiries == 0 || !(c.inquiry_spacing_m > 0.0)) {
    throw std::invalid_argument("synthetic_uhf_run: aisles, tags, inquiries, spacing must be > 0");
  }
  Rng rng = make_rng(c.seed, "fingerprints.synthetic");
  Warehouse w = make_warehouse(c, rng);
  const std::vector<Pose2> truth = sample_route(make_route(c, rng), c.inquiry_spacing_m, c.inquiries);
  const std::vector<Pose2> odo = drift_odometry(c, truth, rng);
  Run run;
  run.info.producer = "rfidslam fingerprints synthetic";
  run.info.seed = c.seed;
  run.info.robot_description.name = "synthetic-uhf";
  run.info.robot_description.T_robot_uhf_antennas = c.T_robot_antennas;
  const std::uint64_t place_seed = derive_seed(c.seed, "fingerprints.synthetic.fading");
  // One detection stream per inquiry, so inquiries are drawn in parallel and in any order.
  const std::uint64_t read_seed = derive_seed(c.seed, "fingerprints.synthetic.reads");
  run.uhf_inquiries.resize(truth.size());
  tbb::parallel_for(std::size_t{0}, truth.size(), [&](std::size_t k) {
    Rng reads_rng(derive_seed(read_seed, std::uint64_t(k)));
    UhfInquiry& q = run.uhf_inquiries[k];
    q = {.t_s = double(k) * c.inquiry_spacing_m / c.speed_m_s, .power_dbm = 30.0, .antennas = {}};
    for (std::size_t a = 0; a < c.T_robot_antennas.size(); ++a) {
      q.antennas.push_back(read_antenna(c, w, truth[k] * c.T_robot_antennas[a], std::uint32_t(a),
                                        place_seed, reads_rng));
    }
  });
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const double t_s = run.uhf_inquiries[k].t_s;
    run.truth.push_back({.t_s = t_s, .pose = truth[k]});
    run.odometry.push_back({t_s, odo[k]});
  }
  for (std::size_t t = 0; t < w.tags.size(); ++t) {
    run.tag_truth.push_back({.tag = TagId{std::uint64_t(t) + 1},
                             .kind = TagTruth::Kind::kUhf,
                             .position = w.tags[t]});
  }
  return run;
}

}  // namespace rfidslam::fingerprints
