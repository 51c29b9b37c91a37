// Comparing the UHF detection model with a measured table of detection fractions by distance
// and bearing (datasets/rfid, LAAS), and fitting the model's free parameters to it.
#pragma once

#include <string>
#include <vector>

#include "rfidslam/sim/uhf_model.hpp"

namespace rfidslam::sim {

/// Detection fraction per (distance bin, |bearing| bin), row-major by distance.
struct DetectionTable {
  int rows = 0;  ///< distance bins, from 0
  int cols = 0;  ///< bearing bins, from 0 (boresight) to 180 deg
  double distance_bin_m = 0.2;
  double bearing_bin_rad = 0.174533;
  std::vector<double> p;  ///< rows * cols values
  double at(int row, int col) const {
    return p[static_cast<std::size_t>(row) * static_cast<std::size_t>(cols) +
             static_cast<std::size_t>(col)];
  }
  /// Throws std::invalid_argument when the sizes disagree.
  void check() const;
};

/// The model's fading-averaged detection probability over each bin of `like` (mean over a 3x3
/// grid of points inside the bin), tag facing the antenna, no walls, reference power.
DetectionTable model_table(const UhfModelConfig& model, const DetectionTable& like);

/// Root-mean-square difference of p over all bins.
double rms_difference(const DetectionTable& a, const DetectionTable& b);

/// Result of fit_uhf_model.
struct UhfFit {
  UhfModelConfig model;
  double rms = 0.0;        ///< over all bins, after the fit
  double rms_start = 0.0;  ///< before
  int evaluations = 0;
};

/// Coordinate descent (step halving) of the lobe parameters (ranges, probabilities, cardioid
/// shape, edge) against the table. The fading sigma, path-loss exponent and everything the
/// table cannot see (walls, facing, reflections) stay as given.
UhfFit fit_uhf_model(const DetectionTable& measured, const UhfModelConfig& start);

}  // namespace rfidslam::sim
