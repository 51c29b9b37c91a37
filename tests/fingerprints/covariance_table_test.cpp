// Covariance table by posterior (Sect. IV-B.3), against hand-computed statistics.
#include "rfidslam/fingerprints/covariance_table.hpp"

#include <gtest/gtest.h>

namespace rfidslam::fingerprints {
namespace {

TEST(RelativePoseStatistics, MeanAndSampleCovarianceByHand) {
  const std::vector<Pose2> p = {Pose2(0.1, 0, 0), Pose2(-0.1, 0, 0), Pose2(0, 0.2, 0.1),
                                Pose2(0, -0.2, -0.1)};
  const Gaussian3 g = relative_pose_statistics(p, 0.01, 0.01);
  EXPECT_NEAR(g.mean.norm(), 0.0, 1e-15);
  EXPECT_NEAR(g.cov(0, 0), 0.02 / 3.0, 1e-15);
  EXPECT_NEAR(g.cov(1, 1), 0.08 / 3.0, 1e-15);
  EXPECT_NEAR(g.cov(2, 2), 0.02 / 3.0, 1e-15);
  EXPECT_NEAR(g.cov(1, 2), 0.04 / 3.0, 1e-15);
  EXPECT_NEAR(g.cov(0, 1), 0.0, 1e-15);
}

TEST(RelativePoseStatistics, FloorsEachStandardDeviation) {
  const Gaussian3 g = relative_pose_statistics({Pose2(0.3, 0, 0)}, 0.05, 0.1);
  EXPECT_NEAR(g.mean.x(), 0.3, 1e-15);
  EXPECT_NEAR(g.cov(0, 0), 0.0025, 1e-15);
  EXPECT_NEAR(g.cov(2, 2), 0.01, 1e-15);
  const Gaussian3 empty = relative_pose_statistics({}, 0.05, 0.1);
  EXPECT_NEAR(empty.cov(1, 1), 0.0025, 1e-15);
}

TEST(CovarianceTable, GroupsPositivesByLeaveOneOutPosteriorAndPoolsSparseBins) {
  // 1-D features: positives at 0..4 (relative x = 0.1 * row), negatives at 5.5..9.5; k = 4.
  TrainingSet t;
  t.features = FeatureMatrix{.dim = 1, .values = {0, 1, 2, 3, 4, 5.5, 6.5, 7.5, 8.5, 9.5}};
  t.positive = {1, 1, 1, 1, 1, 0, 0, 0, 0, 0};
  for (int r = 0; r < 10; ++r) t.relative.push_back(Pose2(0.1 * r, 0, 0));
  const KnnClassifier knn(t.features, t.positive, 4);
  const FingerprintConfig config{.covariance_min_samples = 2, .covariance_min_sigma_m = 1e-3};
  const CovarianceTable table(t, knn, config);
  ASSERT_EQ(table.bins().size(), 5u);
  // Leave-one-out: rows 0, 1, 2 -> p = 1; row 3: 2, 4, 1, 5.5 -> 3/4; row 4: 3, 5.5, 2, 6.5
  // -> 2/4.
  EXPECT_EQ(table.lookup(1.0).samples, 3u);
  EXPECT_EQ(table.lookup(1.0).pooled_samples, 3u);
  EXPECT_NEAR(table.lookup(1.0).relative.mean.x(), 0.1, 1e-12);
  EXPECT_EQ(table.lookup(0.75).samples, 1u);
  EXPECT_EQ(table.lookup(0.75).pooled_samples, 5u);  // too few: pools bins 1/2 and 1
  EXPECT_EQ(table.lookup(0.5).samples, 1u);
  EXPECT_EQ(table.lookup(0.5).pooled_samples, 2u);
  EXPECT_NEAR(table.lookup(0.99).posterior, 1.0, 1e-15);
  EXPECT_EQ(table.lookup(0.0).samples, 0u);
  // About zero (the loop edge's measurement): bin 1 holds x = 0, 0.1, 0.2: sample variance
  // 0.01 plus the squared mean 0.01; about its mean only the variance.
  EXPECT_NEAR(table.lookup(1.0).relative.cov(0, 0), 0.02, 1e-12);
  FingerprintConfig centred = config;
  centred.covariance_about_zero = false;
  EXPECT_NEAR(CovarianceTable(t, knn, centred).lookup(1.0).relative.cov(0, 0), 0.01, 1e-12);
}

}  // namespace
}  // namespace rfidslam::fingerprints
