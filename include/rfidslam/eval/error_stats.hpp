// ErrorStats: the summary every comparison against ground truth reports (DESIGN "Conventions"):
// mean, standard deviation, median, maximum and RMSE of a list of non-negative errors.
#pragma once

#include <cstddef>
#include <span>

namespace rfidslam::eval {

/// Summary of a list of errors, in the errors' unit. With count == 0 every value is NaN.
struct ErrorStats {
  double mean = 0.0;
  double std = 0.0;     ///< population standard deviation (divides by count, as numpy/evo)
  double median = 0.0;  ///< middle value; mean of the two middle values for an even count
  double max = 0.0;
  double rmse = 0.0;  ///< sqrt(mean of squares)
  std::size_t count = 0;
};

/// Summarises errors. Throws std::invalid_argument if one is NaN or infinite.
ErrorStats error_stats(std::span<const double> errors);

}  // namespace rfidslam::eval
