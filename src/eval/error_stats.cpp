#include "rfidslam/eval/error_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace rfidslam::eval {
namespace {

double median_of(std::vector<double> values) {
  const std::size_t n = values.size();
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(values.begin(), mid, values.end());
  if (n % 2 == 1) return *mid;
  const double upper = *mid;
  const double lower = *std::max_element(values.begin(), mid);
  return 0.5 * (lower + upper);
}

}  // namespace

ErrorStats error_stats(std::span<const double> errors) {
  ErrorStats stats;
  stats.count = errors.size();
  if (errors.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan, nan, nan, nan, 0};
  }
  double sum = 0.0;
  double sum_sq = 0.0;
  stats.max = -std::numeric_limits<double>::infinity();
  for (const double e : errors) {
    if (!std::isfinite(e)) throw std::invalid_argument("error_stats: an error is NaN or infinite");
    sum += e;
    sum_sq += e * e;
    stats.max = std::max(stats.max, e);
  }
  const double n = static_cast<double>(errors.size());
  stats.mean = sum / n;
  stats.rmse = std::sqrt(sum_sq / n);
  // Second pass for the variance: sum of squared deviations does not cancel catastrophically.
  double sum_dev_sq = 0.0;
  for (const double e : errors) sum_dev_sq += (e - stats.mean) * (e - stats.mean);
  stats.std = std::sqrt(sum_dev_sq / n);
  stats.median = median_of({errors.begin(), errors.end()});
  return stats;
}

}  // namespace rfidslam::eval
