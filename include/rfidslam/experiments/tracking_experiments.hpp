// The simulated drift table of the tracking issue (Kleiner et al. 2006, Sec. IV, beyond the
// paper's own figures): raw odometry vs EKF (encoders + IMU) vs EKF + slip detector vs + scan
// matching, at the five odometry noise levels, with and without slip zones; filter NEES.
#pragma once

#include "rfidslam/experiments/registry.hpp"
#include "rfidslam/sim/odometry_noise.hpp"
#include "rfidslam/sim/robot_config.hpp"
#include "rfidslam/tracking/slip_detector.hpp"
#include "rfidslam/tracking/tracker.hpp"

namespace rfidslam::experiments {

/// "tracking-drift": one cell per noise level x slip zones (yes/no).
Experiment tracking_drift_experiment();

/// Slip models for the Kleiner robot at one encoder noise level (a detector is trained on its
/// own robot's encoders): the CART tree and the threshold baseline, trained once per level
/// (thread-safe, cached) on 8 simulated coverage drives through slip zones and into obstacles
/// (120 m^2 generated buildings, world seeds 9100..9107), none of which the experiments use.
struct KleinerSlipModels {
  tracking::SlipModel tree;
  tracking::SlipModel threshold;
};
const KleinerSlipModels& kleiner_slip_models(sim::OdometryNoiseLevel level);

/// The tracker's motion noise for a robot simulated with `robot`: what its encoders and IMU
/// really do, not a generic default. The travelled distance d is the mean of the four wheels,
/// so its random walk is wheel_sigma_m / 2 per sqrt(m), and the per-wheel scale errors add a
/// systematic (scale_sigma / 2) x distance, taken as a random walk that equals it over one
/// keyframe distance (`keyframe_distance_m`; what the scan matcher's fusion sees). The IMU's
/// slowly wandering offset (stationary std s, correlation time tau) changes its yaw by a random
/// walk of s sqrt(2 / tau) per sqrt(s); its white reading noise is imu_yaw_white_rad. Slip and
/// stuck are not in this noise: the detector (d := 0, inflated) and, with scan matching, the
/// gate's undetected-slip test handle them. Other fields keep `base`'s values.
tracking::MotionNoise motion_noise_of(const sim::RobotConfig& robot, double keyframe_distance_m,
                                      tracking::MotionNoise base = {});

/// The tracker's settings for a run simulated with `robot`: `config` with the robot's own motion
/// noise (motion_noise_of at config's keyframe distance, its other noise fields kept), so that
/// the fusion of matches and odometry weighs the encoders by what they really do. The one place
/// where rfidslam track, tracking-drift and kleiner-fig3ab's laser tracker make this choice.
tracking::TrackerConfig with_robot_motion_noise(tracking::TrackerConfig config,
                                                const sim::RobotConfig& robot);

}  // namespace rfidslam::experiments
