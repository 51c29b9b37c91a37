// Laser, HF antenna, tag dropping rule, IMU and UHF reader models.
#include "rfidslam/sim/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "rfidslam/world/ray_cast.hpp"

namespace rfidslam::sim {

namespace {

double laser_sigma(const LaserConfig& laser, double range_m) {
  return range_m <= 1.0 ? laser.sigma_near_m : laser.sigma_relative * range_m;
}

// Bounding box of the world grid, grown by `margin`.
std::pair<Vec2, Vec2> world_box(const world::World& world, double margin) {
  const MapLimits& l = world.materials.limits();
  const Vec2 lo = l.origin_m() - Vec2(margin, margin);
  const Vec2 hi = l.origin_m() + Vec2(l.width_m() + margin, l.height_m() + margin);
  return {lo, hi};
}

// Tag ends of the wall-crossing segment sit slightly in front of the tag's face, so the wall
// the tag is mounted on does not count.
constexpr double kTagStandOffCells = 1.5;

}  // namespace

LaserScan simulate_scan(const world::World& world,
                        const Pose2& T_world_robot,
                        const LaserConfig& laser,
                        double t_s,
                        Rng& rng) {
  LaserScan scan;
  scan.t_s = t_s;
  scan.angle_min_rad = -0.5 * laser.fov_rad;
  scan.angle_increment_rad = laser.fov_rad / (laser.beams - 1);
  scan.range_max_m = laser.max_range_m;
  scan.ranges_m.resize(static_cast<std::size_t>(laser.beams));
  const Pose2 T_world_laser = T_world_robot * laser.T_robot_laser;
  std::normal_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int i = 0; i < laser.beams; ++i) {
    const double angle = T_world_laser.yaw() + scan.angle_min_rad + i * scan.angle_increment_rad;
    const world::RayHit hit =
        world::cast_ray(world, T_world_laser.translation(), angle, laser.max_range_m);
    double r = laser.max_range_m;
    const double noise = unit(rng);
    const bool dropout = uniform(rng) < laser.dropout_p;
    if (hit.hit && !dropout) {
      r = hit.range_m + laser_sigma(laser, hit.range_m) * noise;
      r = std::clamp(r, laser.min_range_m, laser.max_range_m);
    }
    scan.ranges_m[static_cast<std::size_t>(i)] = static_cast<float>(r);
  }
  return scan;
}

bool hf_antenna_covers(const HfReaderConfig& hf, const Pose2& T_world_robot, const Vec2& tag) {
  const Pose2 T_world_antenna = T_world_robot * hf.T_robot_antenna;
  const Vec2 local = T_world_antenna.inverse() * tag;
  return std::abs(local.x()) <= 0.5 * hf.antenna_size_m.x() &&
         std::abs(local.y()) <= 0.5 * hf.antenna_size_m.y();
}

SideObstacles side_obstacles(const LaserScan& scan,
                             const Pose2& T_robot_laser,
                             double side_range_m) {
  int left_beams = 0;
  int left_near = 0;
  int right_beams = 0;
  int right_near = 0;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double a = wrap_angle(T_robot_laser.yaw() + scan.angle_min_rad +
                                static_cast<double>(i) * scan.angle_increment_rad);
    const bool near = scan.ranges_m[i] < side_range_m;
    if (a >= deg_to_rad(60.0) && a <= deg_to_rad(120.0)) {
      ++left_beams;
      left_near += near ? 1 : 0;
    } else if (a <= deg_to_rad(-60.0) && a >= deg_to_rad(-120.0)) {
      ++right_beams;
      right_near += near ? 1 : 0;
    }
  }
  SideObstacles s;
  if (left_beams > 0) s.left = static_cast<double>(left_near) / left_beams;
  if (right_beams > 0) s.right = static_cast<double>(right_near) / right_beams;
  return s;
}

double drop_probability(const TagDropperConfig& dropper,
                        int local_tags,
                        const SideObstacles& sides) {
  const double density = std::exp(-local_tags / dropper.density_scale);
  const double narrow =
      dropper.open_weight + (1.0 - dropper.open_weight) * sides.left * sides.right;
  return dropper.base_p * density * narrow;
}

ImuModel::ImuModel(const ImuConfig& config, Rng& rng) : config_(config) {
  std::normal_distribution<double> bias(0.0, config.bias_sigma_rad_s);
  bias_rad_s_ = bias(rng);
}

void ImuModel::advance(double dt_s, Rng& rng) {
  std::normal_distribution<double> unit(0.0, 1.0);
  // The offset starts at 0 (aligned at the start) and relaxes towards N(0, offset_sigma^2).
  const double a = std::exp(-dt_s / config_.offset_tau_s);
  offset_rad_ = a * offset_rad_ + config_.offset_sigma_rad * std::sqrt(1.0 - a * a) * unit(rng);
  gyro_drift_rad_ += bias_rad_s_ * dt_s;
  bias_rad_s_ += config_.bias_walk_rad_s_sqrt_s * std::sqrt(dt_s) * unit(rng);
}

ImuReading ImuModel::read(double t_s, double true_yaw_rad, double true_rate_rad_s, Rng& rng) const {
  std::normal_distribution<double> unit(0.0, 1.0);
  ImuReading r;
  r.t_s = t_s;
  r.yaw_rad = wrap_angle(true_yaw_rad + drift_rad() + config_.yaw_noise_rad * unit(rng));
  r.yaw_rate_rad_s = true_rate_rad_s + bias_rad_s_ + config_.rate_noise_rad_s * unit(rng);
  return r;
}

UhfReader::UhfReader(const UhfReaderConfig& config,
                     const world::World& world,
                     std::uint64_t fading_seed)
    : config_(config),
      tags_(world.uhf_tags),
      index_(world_box(world, 1.0).first, world_box(world, 1.0).second, 2.0),
      fading_(fading_seed, config.model.fading_correlation_m),
      shadowing_(fading_seed ^ 0x736861646f77ULL, config.model.shadowing_correlation_m),
      query_radius_m_(config.model.max_read_range_m(config.power_dbm) + 0.5) {
  for (const world::UhfTag& tag : tags_) {
    index_.insert(tag.position);
    // A Gaussian per tag from its id, like the fading field a property of the world.
    const double g =
        FadingField(fading_seed ^ 0x6d6f756e74ULL, 1.0).value(tag.id.value, Vec2(0.5, 0.5));
    const UhfModelConfig& m = config.model;
    tag_loss_db_.push_back(std::max(0.0, m.mounting_loss_db + m.mounting_sigma_db * g));
  }
}

double UhfReader::fading_db(std::uint32_t tag, std::uint32_t antenna, const Vec2& p) const {
  const std::uint64_t key = mix64(tags_[tag].id.value * 64 + antenna);
  return config_.model.fading_sigma_db * fading_.value(key, p);
}

double UhfReader::shadowing_db(std::uint32_t antenna, const Vec2& p) const {
  return config_.model.shadowing_sigma_db * shadowing_.value(mix64(antenna + 1), p);
}

UhfInquiry UhfReader::inquire(const world::World& world,
                              const Pose2& T_world_robot,
                              double t_s,
                              Rng& rng) {
  const UhfModelConfig& model = config_.model;
  UhfInquiry inquiry;
  inquiry.t_s = t_s;
  inquiry.power_dbm = config_.power_dbm;
  index_.within(T_world_robot.translation(), query_radius_m_, nearby_);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double stand_off = kTagStandOffCells * world.materials.limits().resolution_m();
  for (std::size_t a = 0; a < config_.T_robot_antennas.size(); ++a) {
    const Pose2 T_world_antenna = T_world_robot * config_.T_robot_antennas[a];
    UhfAntennaReads reads;
    reads.antenna = static_cast<std::uint32_t>(a);
    const double shadowing = shadowing_db(reads.antenna, T_world_antenna.translation());
    for (const std::uint32_t i : nearby_) {
      const world::UhfTag& tag = tags_[i];
      const Vec2 to_tag = tag.position - T_world_antenna.translation();
      UhfGeometry g;
      g.distance_m = to_tag.norm();
      g.bearing_rad = std::atan2(to_tag.y(), to_tag.x()) - T_world_antenna.yaw();
      g.incidence_rad = std::atan2(-to_tag.y(), -to_tag.x()) - tag.facing_rad;
      g.tag_loss_db = tag_loss_db_[i];
      const double fading =
          fading_db(i, reads.antenna, T_world_antenna.translation()) + shadowing;
      // Walls are only traced where the tag could be read without them (they only lower p).
      double p = detection_probability(model, g, config_.power_dbm, fading);
      if (p > 1e-6) {
        const Vec2 face(std::cos(tag.facing_rad), std::sin(tag.facing_rad));
        g.walls = world::count_wall_crossings(world, T_world_antenna.translation(),
                                              tag.position + stand_off * face);
        if (g.walls > 0) p = detection_probability(model, g, config_.power_dbm, fading);
      }
      std::uint32_t count = p > 1e-6 ? sample_read_count(p, model.rounds, rng) : 0;
      if (count == 0 && model.reflection_p > 0.0 &&
          uniform(rng) < reflection_probability(model, g, config_.power_dbm, shadowing)) {
        count = 1;  // a read over a reflected path, possibly outside the lobe
      }
      if (count > 0) reads.tags.push_back({tag.id, count});
    }
    std::sort(reads.tags.begin(), reads.tags.end(),
              [](const UhfTagCount& x, const UhfTagCount& y) { return x.tag < y.tag; });
    inquiry.antennas.push_back(std::move(reads));
  }
  return inquiry;
}

}  // namespace rfidslam::sim
