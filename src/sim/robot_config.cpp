// Validation, description and presets of simulated robots.
#include "rfidslam/sim/robot_config.hpp"

#include <cmath>
#include <string>

#include "rfidslam/core/errors.hpp"

namespace rfidslam::sim {

namespace {

void require(bool ok, const std::string& field, const std::string& why) {
  if (!ok) throw ConfigError(field + ": " + why);
}
void require_positive(double v, const std::string& field) {
  require(v > 0.0 && std::isfinite(v), field, "must be positive and finite");
}
void require_non_negative(double v, const std::string& field) {
  require(v >= 0.0 && std::isfinite(v), field, "must be finite and >= 0");
}
void require_probability(double v, const std::string& field) {
  require(v >= 0.0 && v <= 1.0, field, "must be in [0, 1]");
}

void validate_drive(const DriveConfig& d) {
  require_positive(d.track_width_m, "drive.track_width_m");
  require_positive(d.wheelbase_m, "drive.wheelbase_m");
  require_positive(d.radius_m, "drive.radius_m");
  require_positive(d.max_speed_m_s, "drive.max_speed_m_s");
  require_positive(d.max_turn_rate_rad_s, "drive.max_turn_rate_rad_s");
  require_positive(d.max_accel_m_s2, "drive.max_accel_m_s2");
  require_positive(d.max_turn_accel_rad_s2, "drive.max_turn_accel_rad_s2");
}

void validate_controller(const ControllerConfig& c) {
  require_positive(c.lookahead_m, "controller.lookahead_m");
  require_positive(c.goal_tolerance_m, "controller.goal_tolerance_m");
  require(c.turn_in_place_rad > 0.0 && c.turn_in_place_rad <= kPi, "controller.turn_in_place_rad",
          "must be in (0, pi]");
  require_positive(c.heading_gain, "controller.heading_gain");
  require_positive(c.stuck_timeout_s, "controller.stuck_timeout_s");
  require(c.recovery_s >= 0.0, "controller.recovery_s", "must be >= 0");
}

void validate_sensors(const RobotConfig& r) {
  require_positive(r.encoders.ticks_per_metre, "encoders.ticks_per_metre");
  require(r.encoders.rate_hz >= 5.0 && r.encoders.rate_hz <= 1000.0, "encoders.rate_hz",
          "must be in [5, 1000]");
  r.encoders.noise.validate();
  require_probability(r.slip.time_fraction, "slip.time_fraction");
  require(r.slip.time_fraction < 1.0, "slip.time_fraction", "must be < 1");
  require_positive(r.slip.mean_episode_s, "slip.mean_episode_s");
  require_probability(r.slip.min_loss, "slip.min_loss");
  require_probability(r.slip.max_loss, "slip.max_loss");
  require(r.slip.min_loss <= r.slip.max_loss, "slip.min_loss", "must be <= slip.max_loss");
  require(r.slip.max_loss < 1.0, "slip.max_loss", "must be < 1");
  require_non_negative(r.slip.wheel_spread, "slip.wheel_spread");
  require_positive(r.slip.correlation_s, "slip.correlation_s");
  require_non_negative(r.slip.spin_up, "slip.spin_up");
  require_probability(r.slip.stuck_grip_max, "slip.stuck_grip_max");
  require_non_negative(r.slip.firm_jitter_m_s, "slip.firm_jitter_m_s");
  require_non_negative(r.slip.firm_jitter_share, "slip.firm_jitter_share");
  require_non_negative(r.slip.turn_scrub_share, "slip.turn_scrub_share");
  require_positive(r.imu.rate_hz, "imu.rate_hz");
  require(r.imu.yaw_noise_rad >= 0.0 && r.imu.rate_noise_rad_s >= 0.0 &&
              r.imu.bias_sigma_rad_s >= 0.0 && r.imu.bias_walk_rad_s_sqrt_s >= 0.0 &&
              r.imu.offset_sigma_rad >= 0.0,
          "imu", "noise values must be >= 0");
  require_positive(r.imu.offset_tau_s, "imu.offset_tau_s");
  require_positive(r.laser.rate_hz, "laser.rate_hz");
  require(r.laser.fov_rad > 0.0 && r.laser.fov_rad <= 2.0 * kPi, "laser.fov_rad",
          "must be in (0, 2 pi]");
  require(r.laser.beams >= 2 && r.laser.beams <= 100000, "laser.beams", "must be in [2, 100000]");
  require_positive(r.laser.max_range_m, "laser.max_range_m");
  require(r.laser.min_range_m >= 0.0 && r.laser.min_range_m < r.laser.max_range_m,
          "laser.min_range_m", "must be in [0, max_range_m)");
  require(r.laser.sigma_near_m >= 0.0, "laser.sigma_near_m", "must be >= 0");
  require(r.laser.sigma_relative >= 0.0, "laser.sigma_relative", "must be >= 0");
  require_probability(r.laser.dropout_p, "laser.dropout_p");
}

void validate_rfid(const RobotConfig& r) {
  require_positive(r.hf.rate_hz, "hf.rate_hz");
  require(r.hf.antenna_size_m.x() > 0.0 && r.hf.antenna_size_m.y() > 0.0, "hf.antenna_size_m",
          "both sides must be positive");
  require_probability(r.hf.read_p, "hf.read_p");
  require(r.dropper.magazine >= 0, "dropper.magazine", "must be >= 0");
  require_positive(r.dropper.check_every_m, "dropper.check_every_m");
  require_probability(r.dropper.base_p, "dropper.base_p");
  require_positive(r.dropper.density_radius_m, "dropper.density_radius_m");
  require_positive(r.dropper.density_scale, "dropper.density_scale");
  require(r.dropper.min_spacing_m >= 0.0, "dropper.min_spacing_m", "must be >= 0");
  require_positive(r.dropper.side_range_m, "dropper.side_range_m");
  require_probability(r.dropper.open_weight, "dropper.open_weight");
  require(!r.dropper.enabled || r.hf.enabled, "dropper.enabled",
          "needs the HF reader (hf.enabled) to read dropped tags");
  require(!r.dropper.enabled || r.laser.enabled, "dropper.enabled",
          "needs the laser (laser.enabled) to see obstacles left and right");
  require_positive(r.uhf.rate_hz, "uhf.rate_hz");
  require(std::isfinite(r.uhf.power_dbm), "uhf.power_dbm", "must be finite");
  require(!r.uhf.enabled || !r.uhf.T_robot_antennas.empty(), "uhf.antennas",
          "needs at least one antenna");
  r.uhf.model.validate();
}

RobotConfig noise_preset(OdometryNoiseLevel level) {
  RobotConfig r;
  r.name = std::string(to_string(level));
  r.encoders.noise = odometry_noise(level);
  return r;
}

RobotConfig kleiner_preset() {
  RobotConfig r;
  r.name = "kleiner";
  r.uhf.enabled = false;
  return r;
}

RobotConfig vorst_preset() {
  RobotConfig r;
  r.name = "vorst";
  r.drive.max_speed_m_s = 0.4;
  r.hf.enabled = false;
  r.dropper.enabled = false;
  r.imu.enabled = false;
  // Calibrated: mean residual after rigid alignment over the 13 Vorst tours ~1.27 m
  // (test VorstPreset.OdometryResidualMatchesPaper, docs/simulation.md).
  r.encoders.noise = {
      .scale_sigma = 0.0012,
      .track_sigma = 0.0101,
      .wheel_sigma_m = 0.0106,
      .turn_sigma_rad = 0.0312};
  return r;
}

}  // namespace

void RobotConfig::validate() const {
  require(!name.empty(), "name", "must not be empty");
  validate_drive(drive);
  validate_controller(controller);
  validate_sensors(*this);
  validate_rfid(*this);
}

RobotDescription RobotConfig::description() const {
  RobotDescription d;
  d.name = name;
  d.ticks_per_metre = encoders.ticks_per_metre;
  d.track_width_m = drive.track_width_m;
  d.wheelbase_m = drive.wheelbase_m;
  d.T_robot_laser = laser.T_robot_laser;
  d.T_robot_hf_antenna = hf.T_robot_antenna;
  d.hf_antenna_size_m = hf.antenna_size_m;
  if (uhf.enabled) d.T_robot_uhf_antennas = uhf.T_robot_antennas;
  return d;
}

std::vector<Pose2> vorst_uhf_antennas() {
  return {Pose2(0.15, 0.15, deg_to_rad(45.0)), Pose2(-0.15, 0.15, deg_to_rad(135.0)),
          Pose2(0.15, -0.15, deg_to_rad(-45.0)), Pose2(-0.15, -0.15, deg_to_rad(-135.0))};
}

RobotConfig robot_preset(std::string_view name) {
  RobotConfig r;
  if (name == "default") {
    r = RobotConfig{};
  } else if (name == "kleiner") {
    r = kleiner_preset();
  } else if (name == "vorst") {
    r = vorst_preset();
  } else if (const auto level = parse_odometry_noise_level(name)) {
    r = noise_preset(*level);
  } else {
    std::string known;
    for (const std::string& n : robot_preset_names()) known += (known.empty() ? "" : ", ") + n;
    throw ConfigError("preset: unknown robot preset '" + std::string(name) + "' (known: " + known +
                      ")");
  }
  return r;
}

std::vector<std::string> robot_preset_names() {
  std::vector<std::string> names = {"default", "kleiner", "vorst"};
  for (const OdometryNoiseLevel level : kOdometryNoiseLevels) names.emplace_back(to_string(level));
  return names;
}

}  // namespace rfidslam::sim
