#include "rfidslam/eval/error_stats.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "test_support.hpp"

namespace rfidslam::eval {
namespace {

TEST(ErrorStats, KnownValues) {
  const std::vector<double> errors{1.0, 2.0, 3.0, 4.0};
  const ErrorStats s = error_stats(errors);
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));
}

TEST(ErrorStats, OddCountMedianIsMiddleValue) {
  const std::vector<double> errors{5.0, 1.0, 3.0};
  EXPECT_DOUBLE_EQ(error_stats(errors).median, 3.0);
}

TEST(ErrorStats, EmptyGivesCountZeroAndNaN) {
  const ErrorStats s = error_stats(std::vector<double>{});
  EXPECT_EQ(s.count, 0u);
  EXPECT_TRUE(std::isnan(s.mean));
  EXPECT_TRUE(std::isnan(s.rmse));
}

TEST(ErrorStats, RejectsNaN) {
  const std::vector<double> errors{1.0, std::nan("")};
  EXPECT_THROW(error_stats(errors), std::invalid_argument);
}

// Against a brute-force oracle: sorted median, rmse^2 = mean^2 + std^2.
TEST(ErrorStats, MatchesOracleOnRandomLists) {
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> size(1, 40);
  std::exponential_distribution<double> value(2.0);
  for (int trial = 0; trial < testing::kTrials; ++trial) {
    std::vector<double> errors(static_cast<std::size_t>(size(rng)));
    for (double& e : errors) e = value(rng);
    const ErrorStats s = error_stats(errors);
    std::vector<double> sorted = errors;
    std::sort(sorted.begin(), sorted.end());
    const std::size_t n = sorted.size();
    const double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
    EXPECT_DOUBLE_EQ(s.median, median);
    EXPECT_DOUBLE_EQ(s.max, sorted.back());
    EXPECT_NEAR(s.rmse * s.rmse, s.mean * s.mean + s.std * s.std, 1e-12);
    EXPECT_LE(s.mean, s.rmse + 1e-15);
  }
}

}  // namespace
}  // namespace rfidslam::eval
