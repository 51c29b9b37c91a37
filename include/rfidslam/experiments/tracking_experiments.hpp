// The simulated drift table of the tracking issue (Kleiner et al. 2006, Sec. IV, beyond the
// paper's own figures): raw odometry vs EKF (encoders + IMU) vs EKF + slip detector vs + scan
// matching, at the five odometry noise levels, with and without slip zones; filter NEES.
#pragma once

#include "rfidslam/experiments/registry.hpp"
#include "rfidslam/sim/odometry_noise.hpp"
#include "rfidslam/tracking/slip_detector.hpp"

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

}  // namespace rfidslam::experiments
