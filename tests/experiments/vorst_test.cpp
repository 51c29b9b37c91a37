// Table builders of the Vorst experiments, against hand-computed statistics over tours.
#include "rfidslam/experiments/vorst.hpp"

#include <gtest/gtest.h>

namespace rfidslam::experiments {
namespace {

TEST(VorstTables, TableOneAggregatesTourMeansByHand) {
  const std::vector<std::map<std::string, double>> tours = {
      {{"p0.80_mean_m", 0.2}, {"odometry_mean_m", 1.0}},
      {{"p0.80_mean_m", 0.4}, {"odometry_mean_m", 2.0}}};
  EXPECT_EQ(threshold_key(0.8, "mean_m"), "p0.80_mean_m");
  const std::string t = vorst_table1(tours, {0.8});
  // mean 0.3, population std 0.1, median 0.3, max 0.4; the paper's row beside it.
  EXPECT_NE(t.find("| 0.8 | 0.300 +- 0.100 | 0.300 | 0.400 | 0.397 +- 0.105 | 0.412 | 0.568 |"),
            std::string::npos) << t;
  EXPECT_NE(t.find("| odometry | 1.500 +- 0.500 | 1.500 | 2.000 |"), std::string::npos) << t;
}

TEST(VorstTables, TableThreeShowsPowerRowsAndTags) {
  const std::map<double, std::vector<std::map<std::string, double>>> by_power = {
      {0.0, {{{"p0.80_mean_m", 0.5}, {"tags_per_inquiry", 10.0}}}},
      {12.0, {{{"p0.80_mean_m", 0.25}, {"tags_per_inquiry", 3.0}}}}};
  const std::string t = vorst_table3(by_power, 0.8);
  EXPECT_NE(t.find("| full | 0.500 +- 0.000 | 0.500 | 0.500 | 10.0 | 0.446 +- 0.091"),
            std::string::npos) << t;
  EXPECT_NE(t.find("| -12 dB | 0.250 +- 0.000 | 0.250 | 0.250 | 3.0 | 0.259 +- 0.115"),
            std::string::npos) << t;
}

}  // namespace
}  // namespace rfidslam::experiments
