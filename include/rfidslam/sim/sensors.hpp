// Sensor models of the simulated robot, each a small function or class that the simulation
// calls at the sensor's rate: laser scans, IMU yaw, the HF antenna footprint, Kleiner's tag
// dropping rule and the UHF reader's inquiries.
#pragma once

#include <cstdint>
#include <vector>

#include "rfidslam/core/random.hpp"
#include "rfidslam/core/run_data.hpp"
#include "rfidslam/sim/robot_config.hpp"
#include "rfidslam/sim/tag_index.hpp"
#include "rfidslam/sim/uhf_model.hpp"
#include "rfidslam/world/world.hpp"

namespace rfidslam::sim {

/// One scan from the robot at T_world_robot: ray cast (glass and low obstacles let the beam
/// pass), Gaussian range noise (sigma_near_m up to 1 m, sigma_relative * r beyond), dropouts;
/// beams without return read max_range_m.
LaserScan simulate_scan(const world::World& world,
                        const Pose2& T_world_robot,
                        const LaserConfig& laser,
                        double t_s,
                        Rng& rng);

/// True when the tag lies inside the HF antenna's rectangle.
bool hf_antenna_covers(const HfReaderConfig& hf, const Pose2& T_world_robot, const Vec2& tag);

/// Share of laser beams pointing left (60..120 deg) and right (-120..-60 deg) that return
/// closer than side_range_m: the obstacle density beside the robot.
struct SideObstacles {
  double left = 0.0;
  double right = 0.0;
};
SideObstacles side_obstacles(const LaserScan& scan,
                             const Pose2& T_robot_laser,
                             double side_range_m);

/// Kleiner's dropping rule (DESIGN step 5): probability of a drop at one check, rising with
/// fewer local tags and with obstacles on both sides:
///   p = base_p exp(-local_tags / density_scale) (open_weight + (1 - open_weight) left right).
double drop_probability(const TagDropperConfig& dropper,
                        int local_tags,
                        const SideObstacles& sides);

/// Absolute yaw (world frame at the start) with white noise, a bounded slow offset
/// (Gauss-Markov) and, for an integrated gyro, a bias rate that starts at N(0, bias_sigma)
/// and walks (ImuConfig).
class ImuModel {
 public:
  ImuModel(const ImuConfig& config, Rng& rng);
  /// Advances the bias over dt_s with the true yaw rate.
  void advance(double dt_s, Rng& rng);
  /// A reading of the true yaw and yaw rate at t_s.
  ImuReading read(double t_s, double true_yaw_rad, double true_rate_rad_s, Rng& rng) const;
  /// The yaw error now, without white noise: offset plus integrated-gyro drift.
  double drift_rad() const { return offset_rad_ + gyro_drift_rad_; }

 private:
  ImuConfig config_;
  double bias_rad_s_ = 0.0;
  double gyro_drift_rad_ = 0.0;
  double offset_rad_ = 0.0;
};

/// The UHF reader: every antenna inquires every tag near the robot; the tags come from the
/// world (static), held in a spatial index. The fading field is a property of the world.
class UhfReader {
 public:
  UhfReader(const UhfReaderConfig& config, const world::World& world, std::uint64_t fading_seed);
  /// One inquiry from the robot at T_world_robot.
  UhfInquiry inquire(const world::World& world, const Pose2& T_world_robot, double t_s, Rng& rng);
  /// The small-scale fading [dB] that antenna `antenna` sees of tag index `tag` at world point p.
  double fading_db(std::uint32_t tag, std::uint32_t antenna, const Vec2& p) const;
  /// The large-scale shadowing [dB] of antenna `antenna` at world point p (the same for every
  /// tag it reads from there; adds to fading_db).
  double shadowing_db(std::uint32_t antenna, const Vec2& p) const;
  /// The mounting loss [dB] of tag index `tag` (fixed per tag).
  double tag_loss_db(std::uint32_t tag) const { return tag_loss_db_[tag]; }

 private:
  UhfReaderConfig config_;
  std::vector<world::UhfTag> tags_;
  std::vector<double> tag_loss_db_;
  TagIndex index_;
  FadingField fading_;
  FadingField shadowing_;
  double query_radius_m_;
  std::vector<std::uint32_t> nearby_;
};

}  // namespace rfidslam::sim
