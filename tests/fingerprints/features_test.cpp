// Pair features (Eq. 4-5) and scaling to [-1, 1], against hand-computed examples.
#include "rfidslam/fingerprints/features.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_data.hpp"

namespace rfidslam::fingerprints {
namespace {

using testing::counts;
using testing::fingerprint;

TEST(CosineSimilarity, MatchesEquationFiveByHand) {
  // a = (1, 2, 0), b = (0, 2, 1): 4 / (sqrt 5 sqrt 5) = 0.8.
  const SparseCounts a = counts({{1, 1.0}, {2, 2.0}});
  const SparseCounts b = counts({{2, 2.0}, {3, 1.0}});
  EXPECT_NEAR(cosine_similarity(a, b), 0.8, 1e-15);
  EXPECT_EQ(union_size(a, b), 3u);
}

TEST(CosineSimilarity, IsZeroWhenEmptyAndOneForParallelVectors) {
  const SparseCounts a = counts({{4, 1.5}, {9, 0.5}});
  EXPECT_EQ(cosine_similarity({}, {}), 0.0);
  EXPECT_EQ(cosine_similarity(a, {}), 0.0);
  EXPECT_EQ(union_size(a, {}), 2u);
  EXPECT_NEAR(cosine_similarity(a, counts({{4, 3.0}, {9, 1.0}})), 1.0, 1e-15);
  EXPECT_EQ(cosine_similarity(a, counts({{5, 1.0}})), 0.0);
}

TEST(CosineSimilarity, IsSymmetricAndInUnitIntervalOnRandomVectors) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::uint64_t> tag(0, 30);
  std::uniform_real_distribution<double> w(0.1, 5.0);
  for (int trial = 0; trial < 200; ++trial) {
    SparseCounts a;
    SparseCounts b;
    for (std::uint64_t t = 0; t < 30; ++t) {
      if (tag(rng) < 8) a.push_back({TagId{t}, w(rng)});
      if (tag(rng) < 8) b.push_back({TagId{t}, w(rng)});
    }
    const double c = cosine_similarity(a, b);
    EXPECT_GE(c, 0.0);
    EXPECT_LE(c, 1.0 + 1e-12);
    EXPECT_DOUBLE_EQ(c, cosine_similarity(b, a));
    EXPECT_LE(union_size(a, b), a.size() + b.size());
  }
}

TEST(PairFeatures, InterleavesCosineAndLogUnionPerAntenna) {
  const Fingerprint a = fingerprint(0, 0, {counts({{1, 1.0}, {2, 2.0}}), {}});
  const Fingerprint b = fingerprint(0, 0, {counts({{2, 2.0}, {3, 1.0}}), {}});
  const std::vector<double> m = pair_features(a, b);
  ASSERT_EQ(m.size(), 4u);
  EXPECT_NEAR(m[0], 0.8, 1e-15);
  EXPECT_NEAR(m[1], 1.3862943611198906, 1e-15);  // log(3 + 1)
  EXPECT_EQ(m[2], 0.0);                          // both empty: cos := 0
  EXPECT_EQ(m[3], 0.0);                          // log(0 + 1)
  const Fingerprint one_antenna = fingerprint(0, 0, {counts({{1, 1.0}})});
  EXPECT_THROW(pair_features(a, one_antenna), std::invalid_argument);
}

TEST(FeatureScaler, MapsTrainingRangeToMinusOneOneByHand) {
  FeatureMatrix m{.dim = 3, .values = {0.0, 10.0, 5.0, 1.0, 20.0, 5.0, 0.5, 15.0, 5.0}};
  const FeatureScaler scaler(m);
  EXPECT_TRUE(scaler.has_minimum(m.row(0)));
  EXPECT_FALSE(scaler.has_minimum(m.row(2)));  // constant dimension 2 is never "at -1"
  std::vector<double> q = {0.25, 25.0, 7.0};
  scaler.apply(q);
  EXPECT_DOUBLE_EQ(q[0], -0.5);
  EXPECT_DOUBLE_EQ(q[1], 2.0);  // not clipped
  EXPECT_DOUBLE_EQ(q[2], 0.0);
  scaler.apply(m);
  EXPECT_DOUBLE_EQ(m.row(0)[0], -1.0);
  EXPECT_DOUBLE_EQ(m.row(1)[1], 1.0);
  EXPECT_DOUBLE_EQ(m.row(2)[0], 0.0);
  EXPECT_THROW(FeatureScaler(FeatureMatrix{.dim = 3, .values = {}}), std::invalid_argument);
}

}  // namespace
}  // namespace rfidslam::fingerprints
