// The experiment of Kleiner et al. (2006) Fig. 3c, as a sweep over the explore module's
// single-run function (Vorst & Zell's tables: vorst_experiments.hpp).
#pragma once

#include "rfidslam/experiments/registry.hpp"

namespace rfidslam::experiments {

/// Fig. 3c: exploration score of 1-5 robots on 263/589/1240 m^2, coordination none, rfid,
/// full and radio.
Experiment kleiner_fig3c_experiment();
/// The utility study on the cells where rfid was weakest: gamma, visit radius, saturation, tag
/// spacing, on the same starts as none and full.
Experiment kleiner_fig3c_utility_experiment();

}  // namespace rfidslam::experiments
