// The experiments of Vorst & Zell (2010) Tables I-III, as sweeps over run_vorst_tour
// (vorst.hpp): on the generated Vorst-like world, and on worlds from dataset maps.
#pragma once

#include "rfidslam/experiments/registry.hpp"

namespace rfidslam::experiments {

/// Table I (residual error per threshold) over the 13 tours of 68-295 m, full power.
Experiment vorst_table1_experiment();
/// Table II (error and number of inferred constraints per threshold), same runs as Table I.
Experiment vorst_table2_experiment();
/// Table III: power full, -4, -8, -12 dB on seven tours, with tags per inquiry.
Experiment vorst_table3_experiment();
/// Tables I-III on a world from ../shared/datasets/maps (aws_small_house, a ROS map of a house,
/// 156 m^2) with UHF tags placed at the Vorst density: 13 tours at full power and the first
/// seven at -4, -8, -12 dB.
Experiment vorst_maps_experiment();
/// Tables I and III against the tours' lateral wander (sim::WanderConfig::sigma_m 0, 0.1, 0.2,
/// 0.3, 0.4 m, correlation 1.5 m): per sigma the 13 tours at full power and the first seven at
/// -4, -8, -12 dB, paired seeds; wander.md holds the curve.
Experiment vorst_wander_experiment();

}  // namespace rfidslam::experiments
