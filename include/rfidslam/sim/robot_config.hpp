// Configuration of one simulated robot: drive and controller, encoders and their noise, wheel
// slip, IMU, laser, HF reader and tag dropper, UHF reader; and the named presets.
// Values and their sources: docs/simulation.md.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "rfidslam/core/angle.hpp"
#include "rfidslam/core/pose2.hpp"
#include "rfidslam/core/run_data.hpp"
#include "rfidslam/sim/odometry_noise.hpp"
#include "rfidslam/sim/uhf_model.hpp"

namespace rfidslam::sim {

/// Geometry and limits of the skid-steer base.
struct DriveConfig {
  double track_width_m = 0.40;         ///< effective (kinematic) track width [m]
  double wheelbase_m = 0.30;           ///< front to rear axle [m]
  double radius_m = 0.25;              ///< footprint radius for collisions [m]
  double max_speed_m_s = 0.5;          ///< forward speed limit [m/s]
  double max_turn_rate_rad_s = 1.0;    ///< turn-rate limit [rad/s]
  double max_accel_m_s2 = 0.5;         ///< forward acceleration limit [m/s^2]
  double max_turn_accel_rad_s2 = 3.0;  ///< turn acceleration limit [rad/s^2]
};

/// Waypoint follower (pure pursuit with turning on the spot) and stuck recovery.
struct ControllerConfig {
  double lookahead_m = 0.35;                    ///< pursuit point distance along the path [m]
  double goal_tolerance_m = 0.15;               ///< waypoint reached within this distance [m]
  double turn_in_place_rad = deg_to_rad(60.0);  ///< turn on the spot above this heading error
  double heading_gain = 2.0;                    ///< turn rate per rad of heading error [1/s]
  double stuck_timeout_s = 1.5;  ///< pushing this long without progress starts a recovery
  double recovery_s = 1.5;       ///< recovery: back away from the obstacle this long [s]
};

/// Wheel encoders: resolution, rate and error model.
struct EncoderConfig {
  double ticks_per_metre = 2000.0;  ///< ticks per metre of wheel surface travel
  double rate_hz = 50.0;            ///< records per second (also the simulation step)
  OdometryNoise noise = odometry_noise(OdometryNoiseLevel::kMedium);
};

/// Wheel traction: slip on loose ground (slip cells of the world), spin while pushing against
/// an obstacle, and the small per-wheel disagreement on firm ground (docs/simulation.md).
///
/// Slip episodes: a two-state Markov chain per robot; on loose ground the robot slips
/// `time_fraction` of the time in episodes of mean length `mean_episode_s`. An episode has a
/// mean wheel slip ratio uniform in [min_loss, max_loss]; each wheel's own slip ratio deviates
/// from it by `wheel_spread` (a per-wheel Ornstein-Uhlenbeck process with correlation time
/// `correlation_s`). A wheel with slip ratio s spins at (1 + spin_up s) times its commanded
/// speed (PWM-driven DC motor unloaded by the lost traction) and its contact moves the ground
/// at (1 - s) of its surface speed; each side's ground speed is the mean of its two wheels'.
/// Pushing against an obstacle: the body does not translate; each wheel turns at
/// (1 + spin_up)(1 - grip) of its commanded speed over the ground, grip uniform in
/// [0, stuck_grip_max] per wheel and episode (a gripping wheel stalls, a loose one spins).
/// Firm ground: each wheel's speed deviates by (firm_jitter_m_s + firm_jitter_share |v_i| +
/// turn_scrub_share |w| B/2) times the same unit process (motor speed ripple, load transfer
/// while skid-steering); the body follows the wheels, so the encoders agree with it.
struct SlipConfig {
  double time_fraction = 0.5;       ///< share of time slipping on loose ground [-]
  double mean_episode_s = 0.8;      ///< mean slip episode [s]
  double min_loss = 0.5;            ///< least mean wheel slip ratio of an episode [-]
  double max_loss = 0.95;           ///< largest mean wheel slip ratio of an episode [-]
  double wheel_spread = 0.3;        ///< std of a wheel's slip ratio around the episode's [-]
  double correlation_s = 0.3;       ///< correlation time of the per-wheel variation [s]
  double spin_up = 0.5;             ///< speed gain of a fully slipping wheel [-]
  double stuck_grip_max = 0.8;      ///< largest grip of a wheel pushing an obstacle [-]
  double firm_jitter_m_s = 0.002;   ///< firm-ground wheel speed deviation, constant [m/s]
  double firm_jitter_share = 0.01;  ///< ... proportional to the wheel's speed [-]
  double turn_scrub_share = 0.05;   ///< ... proportional to the turning speed w B/2 [-]
};

/// An orientation sensor like Kleiner's InterSense IMU: absolute yaw (gyro fused with gravity
/// and the magnetic field), so its error does not accumulate: white noise plus a slowly
/// wandering offset (first-order Gauss-Markov, bounded by offset_sigma_rad; InertiaCube2
/// datasheet: 1 deg RMS yaw). An integrated-gyro sensor is configured with a bias rate
/// (bias_sigma_rad_s, bias_walk_rad_s_sqrt_s), whose yaw error grows without bound.
struct ImuConfig {
  bool enabled = true;
  double rate_hz = 50.0;
  double yaw_noise_rad = deg_to_rad(0.1);     ///< white noise on yaw, std
  double rate_noise_rad_s = deg_to_rad(0.5);  ///< white noise on yaw rate, std
  double offset_sigma_rad = deg_to_rad(1.0);  ///< stationary std of the slow yaw offset
  double offset_tau_s = 300.0;                ///< correlation time of the yaw offset
  double bias_sigma_rad_s = 0.0;              ///< integrated gyro: initial bias rate, std
  double bias_walk_rad_s_sqrt_s = 0.0;        ///< integrated gyro: bias-rate random walk
};

/// Hokuyo URG-04LX-like laser range finder.
struct LaserConfig {
  bool enabled = true;
  double rate_hz = 10.0;
  double fov_rad = deg_to_rad(240.0);
  int beams = 682;
  double max_range_m = 4.0;
  double min_range_m = 0.02;
  double sigma_near_m = 0.01;    ///< range noise std up to 1 m [m]
  double sigma_relative = 0.01;  ///< range noise std beyond 1 m, share of range [-]
  double dropout_p = 0.002;      ///< chance that a beam reads max range anyway [-]
  Pose2 T_robot_laser{0.15, 0.0, 0.0};
};

/// HF (13.56 MHz) reader with a flat antenna under the robot.
struct HfReaderConfig {
  bool enabled = true;
  double rate_hz = 5.0;             ///< polls per second
  Vec2 antenna_size_m{0.20, 0.30};  ///< along and across the heading [m]
  Pose2 T_robot_antenna{0.0, 0.0, 0.0};
  double read_p = 0.95;  ///< chance per poll to read a tag inside the antenna
};

/// Tag dropper with Kleiner's rule: probability per check rises when few tags lie near and the
/// laser sees obstacles left and right (narrow passages).
struct TagDropperConfig {
  bool enabled = true;
  int magazine = 100;             ///< tags on board
  double check_every_m = 0.25;    ///< a drop decision after each such travel [m]
  double base_p = 0.12;           ///< probability per check in a narrow, tag-free place
  double density_radius_m = 2.5;  ///< tags within this radius count as local [m]
  double density_scale = 0.5;     ///< p falls as exp(-n_local / density_scale)
  double min_spacing_m = 1.0;     ///< never drop closer than this to a known tag [m]
  double side_range_m = 1.5;      ///< laser returns closer than this count as obstacles [m]
  double open_weight = 0.15;      ///< factor in the open (no side obstacles) [-]
  Pose2 T_robot_dropper{-0.20, 0.0, 0.0};
};

/// Four antennas in two pairs, each pair spanning 90 deg: front-left/rear-left at +45/+135 deg
/// and front-right/rear-right at -45/-135 deg (interpretation of Vorst 2010).
std::vector<Pose2> vorst_uhf_antennas();

/// UHF reader with its antennas (boresight = antenna frame's +x).
struct UhfReaderConfig {
  bool enabled = true;
  double rate_hz = 4.0;     ///< inquiries per second
  double power_dbm = 30.0;  ///< transmit power per antenna
  std::vector<Pose2> T_robot_antennas = vorst_uhf_antennas();
  UhfModelConfig model;
};

/// Everything about one simulated robot.
struct RobotConfig {
  std::string name = "default";
  DriveConfig drive;
  ControllerConfig controller;
  EncoderConfig encoders;
  SlipConfig slip;
  ImuConfig imu;
  LaserConfig laser;
  HfReaderConfig hf;
  TagDropperConfig dropper;
  UhfReaderConfig uhf;
  /// Throws ConfigError naming the first bad field (e.g. "laser.beams: must be >= 2").
  void validate() const;
  /// The geometry a run records for estimators.
  RobotDescription description() const;
};

/// Presets: "default" (every sensor, drops HF tags, medium noise), "kleiner" (HF, laser, IMU,
/// no UHF), "vorst" (UHF, laser, no HF, odometry calibrated to Vorst's 1.27 m), and
/// "clean"/"low"/"medium"/"high"/"bad" (the default robot at that odometry noise level).
RobotConfig robot_preset(std::string_view name);
/// Names accepted by robot_preset.
std::vector<std::string> robot_preset_names();

}  // namespace rfidslam::sim
