// Training pairs, labels (Eq. 6), scaling and LC+ outlier removal, against hand examples.
#include "rfidslam/fingerprints/training.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_data.hpp"

namespace rfidslam::fingerprints {
namespace {

using testing::counts;
using testing::fingerprint;

TEST(IsPositivePair, FollowsEquationSixAtItsBoundaries) {
  const FingerprintConfig c;
  EXPECT_TRUE(is_positive_pair(Pose2(0, 0, 0), Pose2(0.49, 0, 0), c));
  EXPECT_FALSE(is_positive_pair(Pose2(0, 0, 0), Pose2(0.3, 0.4, 0), c));  // exactly 0.5 m
  EXPECT_TRUE(is_positive_pair(Pose2(0, 0, 0), Pose2(0, 0, deg_to_rad(30.0) - 1e-12), c));
  EXPECT_FALSE(is_positive_pair(Pose2(0, 0, 0), Pose2(0, 0, deg_to_rad(30.1)), c));
  EXPECT_TRUE(is_positive_pair(Pose2(0, 0, 3.1), Pose2(0, 0, -3.1), c));  // wrapped
}

std::vector<Fingerprint> at_travel(const std::vector<double>& travel) {
  std::vector<Fingerprint> f;
  for (double d : travel) f.push_back(fingerprint(d, 0.0, {counts({{1, 1.0}})}));
  return f;
}

TEST(TrainingPairs, AreThePairsLessThanTenMetresApartInTravel) {
  const auto pairs = training_pairs(at_travel({0.0, 4.0, 9.9, 10.0, 15.0}), {});
  const std::vector<std::pair<std::size_t, std::size_t>> expected = {
      {0, 1}, {0, 2}, {1, 2}, {1, 3}, {2, 3}, {2, 4}, {3, 4}};
  EXPECT_EQ(pairs, expected);
}

TEST(TrainingPairs, BoundedSampleIsSeededAndNearTheCap) {
  std::vector<double> travel;
  for (int k = 0; k < 2000; ++k) travel.push_back(0.25 * k);  // 39 partners each
  const auto all = training_pairs(at_travel(travel), {});
  ASSERT_GT(all.size(), 70000u);
  const FingerprintConfig capped{.max_training_samples = 5000};
  const auto a = training_pairs(at_travel(travel), capped);
  EXPECT_NEAR(double(a.size()), 5000.0, 300.0);
  EXPECT_EQ(a, training_pairs(at_travel(travel), capped));
  const FingerprintConfig other{.max_training_samples = 5000, .seed = 99};
  EXPECT_NE(a, training_pairs(at_travel(travel), other));
}

TEST(MakeTrainingSet, LabelsScalesAndDropsPositivesWithAnEntryAtMinusOne) {
  // One antenna. 0 and 1 lie 0.2 m apart (LC+), 2 and 3 0.1 m apart (LC+), the rest >= 3 m.
  const std::vector<Fingerprint> g = {
      fingerprint(0.0, 0, {counts({{1, 1.0}, {2, 1.0}, {5, 1.0}})}, Pose2(0, 0, 0)),
      fingerprint(0.2, 0, {counts({{1, 1.0}, {2, 1.0}, {5, 1.0}})}, Pose2(0.2, 0, 0)),
      fingerprint(3.2, 0, {counts({{3, 1.0}})}, Pose2(3.2, 0, 0)),
      fingerprint(3.3, 0, {counts({{4, 1.0}})}, Pose2(3.3, 0, 0)),
  };
  // (0,1): cos 1, |u| 3, LC+.  (0,2) (0,3) (1,2) (1,3): cos 0, |u| 4, LC-.
  // (2,3): cos 0 (its minimum, scaled -1), |u| 2, LC+: removed as an outlier.
  const TrainingSet set = make_training_set(g, {});
  EXPECT_EQ(set.pairs_considered, 6u);
  EXPECT_EQ(set.outliers_removed, 1u);
  ASSERT_EQ(set.size(), 5u);
  EXPECT_EQ(set.positives(), 1u);
  EXPECT_EQ(set.first[0], 0u);
  EXPECT_EQ(set.second[0], 1u);
  EXPECT_EQ(set.positive[0], 1u);
  EXPECT_DOUBLE_EQ(set.features.row(0)[0], 1.0);
  const double log_u = -1.0 + 2.0 * (std::log(4.0) - std::log(3.0)) / (std::log(5.0) - std::log(3.0));
  EXPECT_NEAR(set.features.row(0)[1], log_u, 1e-12);
  EXPECT_DOUBLE_EQ(set.features.row(1)[0], -1.0);
  EXPECT_DOUBLE_EQ(set.features.row(1)[1], 1.0);
  EXPECT_NEAR(set.relative[0].x(), 0.2, 1e-12);
  const TrainingSet all =
      make_training_set(g, FingerprintConfig{.remove_positive_outliers = false});
  EXPECT_EQ(all.size(), 6u);
  EXPECT_EQ(all.positives(), 2u);
}

}  // namespace
}  // namespace rfidslam::fingerprints
