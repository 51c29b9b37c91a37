// Normalised estimation error squared (NEES) for filter consistency (Bar-Shalom et al.,
// "Estimation with Applications to Tracking and Navigation", 2001, Sec. 5.4): for an estimate
// N(x, P) of truth x*, e = x - x* and NEES = e^T P^-1 e, chi-square with dim(x) degrees of
// freedom when the filter is consistent. The mean of N independent NEES values times N is
// chi-square with N * dim degrees of freedom, which gives the two-sided bounds below.
#pragma once

#include <cstddef>
#include <span>

#include "rfidslam/core/gaussian.hpp"

namespace rfidslam::eval {

/// NEES of a pose estimate; e = (x - x*, y - y*, wrap(yaw - yaw*)) in the world frame, the
/// frame of PoseWithCovariance::cov. Throws std::invalid_argument if cov is not positive definite.
double nees(const PoseWithCovariance& estimate, const Pose2& truth);

/// NEES of a position estimate (2 degrees of freedom).
double nees(const Gaussian2& estimate, const Vec2& truth);

/// P(X <= x) for X ~ chi-square(dof). Throws std::invalid_argument for dof <= 0.
double chi_square_cdf(double x, double dof);

/// The x with chi_square_cdf(x, dof) = p, for 0 < p < 1.
double chi_square_quantile(double p, double dof);

/// Two-sided interval that holds the mean of `samples` NEES values with probability
/// `confidence` if the estimator is consistent.
struct NeesBounds {
  double lower = 0.0;
  double upper = 0.0;
};
NeesBounds mean_nees_bounds(int dof, std::size_t samples, double confidence = 0.95);

struct NeesSummary {
  double mean = 0.0;
  std::size_t count = 0;
  NeesBounds bounds;
  bool consistent = false;  ///< bounds.lower <= mean <= bounds.upper
};

/// Mean NEES of values of `dof` degrees of freedom with its bounds. Throws
/// std::invalid_argument for an empty list.
NeesSummary summarize_nees(std::span<const double> nees_values, int dof, double confidence = 0.95);

}  // namespace rfidslam::eval
