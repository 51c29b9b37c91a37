// Model-vs-table comparison and the coordinate-descent fit of the UHF lobes.
#include "rfidslam/sim/uhf_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rfidslam::sim {

namespace {

// One fitted parameter: where it lives, its bounds and the first step.
struct FreeParameter {
  double UhfModelConfig::*field;
  double lo;
  double hi;
  double step;
};

const std::vector<FreeParameter>& free_parameters() {
  static const std::vector<FreeParameter> params = {
      {&UhfModelConfig::main_range_m, 2.0, 6.0, 0.4},
      {&UhfModelConfig::cardioid_a, 0.0, 1.0, 0.1},
      {&UhfModelConfig::p_max, 0.5, 1.0, 0.05},
      {&UhfModelConfig::tail_range_m, 0.0, 10.0, 0.8},
      {&UhfModelConfig::tail_p, 0.0, 1.0, 0.1},
      {&UhfModelConfig::tail_cos_exponent, 0.0, 20.0, 1.0},
      {&UhfModelConfig::back_range_m, 0.0, 4.0, 0.3},
      {&UhfModelConfig::back_p, 0.0, 1.0, 0.1},
      {&UhfModelConfig::edge_db, 0.1, 5.0, 0.5},
  };
  return params;
}

}  // namespace

void DetectionTable::check() const {
  if (rows <= 0 || cols <= 0 || p.size() != static_cast<std::size_t>(rows * cols) ||
      !(distance_bin_m > 0.0) || !(bearing_bin_rad > 0.0)) {
    throw std::invalid_argument("DetectionTable: sizes or bin widths are inconsistent");
  }
}

DetectionTable model_table(const UhfModelConfig& model, const DetectionTable& like) {
  like.check();
  DetectionTable out = like;
  constexpr int kSub = 3;
  for (int r = 0; r < like.rows; ++r) {
    for (int c = 0; c < like.cols; ++c) {
      double sum = 0.0;
      for (int i = 0; i < kSub; ++i) {
        for (int j = 0; j < kSub; ++j) {
          UhfGeometry g;
          g.distance_m = (r + (i + 0.5) / kSub) * like.distance_bin_m;
          g.bearing_rad = std::min((c + (j + 0.5) / kSub) * like.bearing_bin_rad, 3.14159);
          sum += mean_detection_probability(model, g, model.reference_power_dbm);
        }
      }
      out.p[static_cast<std::size_t>(r * like.cols + c)] = sum / (kSub * kSub);
    }
  }
  return out;
}

double rms_difference(const DetectionTable& a, const DetectionTable& b) {
  a.check();
  b.check();
  if (a.p.size() != b.p.size()) throw std::invalid_argument("rms_difference: sizes differ");
  double sum = 0.0;
  for (std::size_t i = 0; i < a.p.size(); ++i) sum += (a.p[i] - b.p[i]) * (a.p[i] - b.p[i]);
  return std::sqrt(sum / static_cast<double>(a.p.size()));
}

UhfFit fit_uhf_model(const DetectionTable& measured, const UhfModelConfig& start) {
  UhfFit fit;
  fit.model = start;
  auto cost = [&](const UhfModelConfig& m) {
    ++fit.evaluations;
    return rms_difference(model_table(m, measured), measured);
  };
  fit.rms_start = cost(fit.model);
  fit.rms = fit.rms_start;
  std::vector<double> steps;
  for (const FreeParameter& p : free_parameters()) steps.push_back(p.step);
  constexpr int kSweeps = 12;
  for (int sweep = 0; sweep < kSweeps; ++sweep) {
    for (std::size_t k = 0; k < free_parameters().size(); ++k) {
      const FreeParameter& p = free_parameters()[k];
      bool improved = false;
      for (const double sign : {1.0, -1.0}) {
        UhfModelConfig trial = fit.model;
        trial.*p.field = std::clamp(trial.*p.field + sign * steps[k], p.lo, p.hi);
        const double c = cost(trial);
        if (c < fit.rms) {
          fit.rms = c;
          fit.model = trial;
          improved = true;
          break;
        }
      }
      if (!improved) steps[k] *= 0.5;
    }
  }
  return fit;
}

}  // namespace rfidslam::sim
