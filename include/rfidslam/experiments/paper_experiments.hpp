// The experiments of Vorst & Zell (2010) Tables I-III and Kleiner et al. (2006) Fig. 3c, as
// sweeps over the fingerprints and explore modules' single-run functions.
#pragma once

#include "rfidslam/experiments/registry.hpp"

namespace rfidslam::experiments {

/// Table I (residual error per threshold) over the 13 tours of 68-295 m, full power.
Experiment vorst_table1_experiment();
/// Table II (error and number of inferred constraints per threshold), same runs as Table I.
Experiment vorst_table2_experiment();
/// Table III: power full, -4, -8, -12 dB on seven tours, with tags per inquiry.
Experiment vorst_table3_experiment();
/// Fig. 3c: exploration score of 1-5 robots on 263/589/1240 m^2, coordination none, rfid,
/// full and radio.
Experiment kleiner_fig3c_experiment();

}  // namespace rfidslam::experiments
