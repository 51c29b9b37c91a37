// Properties every parsed laser log must have, shared by the laser-log fuzzers.
#pragma once
#include <cmath>
#include <cstdlib>

#include "rfidslam/core/run_data.hpp"

namespace rfidslam::fuzz {

/// Aborts (a libFuzzer finding) unless the scans are in time order with finite ranges.
inline void check_scans(const Run& run) {
  for (std::size_t i = 1; i < run.scans.size(); ++i) {
    if (run.scans[i].t_s < run.scans[i - 1].t_s) std::abort();
  }
  for (const LaserScan& scan : run.scans) {
    for (const float r : scan.ranges_m) {
      if (!std::isfinite(r)) std::abort();
    }
  }
}

}  // namespace rfidslam::fuzz
