// k-NN classifier (Eq. 7-8): nanoflann tree against a brute-force scan, and hand examples.
#include "rfidslam/fingerprints/knn.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace rfidslam::fingerprints {
namespace {

std::vector<Neighbour> brute_force(const FeatureMatrix& m,
                                   std::span<const double> q,
                                   std::size_t k) {
  std::vector<Neighbour> all;
  for (std::size_t r = 0; r < m.rows(); ++r) {
    double d = 0.0;
    for (std::size_t c = 0; c < m.dim; ++c) d += (m.row(r)[c] - q[c]) * (m.row(r)[c] - q[c]);
    all.push_back({r, d});
  }
  std::sort(all.begin(), all.end(),
            [](const Neighbour& a, const Neighbour& b) { return a.distance_sq < b.distance_sq; });
  all.resize(std::min(k, all.size()));
  return all;
}

TEST(KnnClassifier, MatchesBruteForceOnRandomEightDimensionalData) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  FeatureMatrix m{.dim = 8, .values = {}};
  std::vector<std::uint8_t> labels;
  for (int r = 0; r < 3000; ++r) {
    for (int c = 0; c < 8; ++c) m.values.push_back(u(rng));
    labels.push_back(m.values[m.values.size() - 8] + m.values[m.values.size() - 7] > 0.3);
  }
  const KnnClassifier knn(m, labels, 16);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> q(8);
    for (double& x : q) x = u(rng);
    const auto expected = brute_force(m, q, 16);
    const auto got = knn.neighbours(q, 16);
    ASSERT_EQ(got.size(), expected.size());
    std::size_t positives = 0;
    for (std::size_t n = 0; n < got.size(); ++n) {
      EXPECT_EQ(got[n].index, expected[n].index);  // continuous data: no ties
      EXPECT_NEAR(got[n].distance_sq, expected[n].distance_sq, 1e-12);
      positives += labels[expected[n].index];
    }
    EXPECT_DOUBLE_EQ(knn.posterior(q), double(positives) / 16.0);
  }
}

TEST(KnnClassifier, LeaveOneOutMatchesBruteForceOnAManyLeafTree) {
  // Session 8 stores the rows in the tree's leaf order: training row i is found by position.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  FeatureMatrix m{.dim = 4, .values = {}};
  std::vector<std::uint8_t> labels;
  for (int r = 0; r < 2000; ++r) {
    for (int c = 0; c < 4; ++c) m.values.push_back(u(rng));
    labels.push_back(m.values[m.values.size() - 4] > 0.0);
  }
  const KnnClassifier knn(m, labels, 16);
  for (std::size_t i = 0; i < m.rows(); i += 7) {
    const auto nearest = brute_force(m, m.row(i), 17);  // row i itself first (distance 0)
    ASSERT_EQ(nearest.front().index, i);
    std::size_t positives = 0;
    for (std::size_t n = 1; n < nearest.size(); ++n) positives += labels[nearest[n].index];
    EXPECT_DOUBLE_EQ(knn.posterior_without(i), double(positives) / 16.0) << "row " << i;
  }
}

TEST(KnnClassifier, PosteriorIsTheShareOfPositivesByHand) {
  // 1-D rows 0..9; labels positive for rows >= 5. Query 5.2, k = 4: rows 5, 6, 4, 7 -> 3/4.
  FeatureMatrix m{.dim = 1, .values = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}};
  const KnnClassifier knn(m, {0, 0, 0, 0, 0, 1, 1, 1, 1, 1}, 4);
  const std::vector<double> q = {5.2};
  EXPECT_DOUBLE_EQ(knn.posterior(q), 0.75);
  // Leave-one-out of row 5: neighbours 4, 6, 3, 7 (or 4, 6, 7, 3) -> 2/4.
  EXPECT_DOUBLE_EQ(knn.posterior_without(5), 0.5);
  // Row 9: 8, 7, 6, 5 -> 1.
  EXPECT_DOUBLE_EQ(knn.posterior_without(9), 1.0);
}

TEST(KnnClassifier, UsesAllRowsWhenFewerThanKAndRejectsBadInput) {
  FeatureMatrix m{.dim = 2, .values = {0, 0, 1, 1}};
  const KnnClassifier knn(m, {1, 0}, 16);
  const std::vector<double> q = {0.1, 0.1};
  EXPECT_EQ(knn.neighbours(q, 16).size(), 2u);
  EXPECT_DOUBLE_EQ(knn.posterior(q), 0.5);
  EXPECT_THROW(KnnClassifier(FeatureMatrix{.dim = 2, .values = {}}, {}, 16), std::invalid_argument);
  EXPECT_THROW(KnnClassifier(m, {1}, 16), std::invalid_argument);
  EXPECT_THROW(KnnClassifier(m, {1, 0}, 0), std::invalid_argument);
  const std::vector<double> wrong = {0.1};
  EXPECT_THROW(knn.posterior(wrong), std::invalid_argument);
}

TEST(KnnClassifier, SurelyBelowByHand) {
  // 1-D rows 0..19, LC+ at 10..19; k = 4, cut 0.5: below means at most 1 LC+ of 4.
  FeatureMatrix m{.dim = 1, .values = {}};
  std::vector<std::uint8_t> labels;
  for (int r = 0; r < 20; ++r) {
    m.values.push_back(r);
    labels.push_back(r >= 10);
  }
  const KnnClassifier knn(m, labels, 4);
  const std::vector<double> far = {2.0};    // neighbours 2, 1, 3, 0 (or 4): 0 of 4
  const std::vector<double> edge = {9.2};   // 9, 10, 8, 11: 2 of 4, p = 0.5
  const std::vector<double> inside = {15.0};
  EXPECT_TRUE(knn.surely_below(far, 0.5));
  EXPECT_FALSE(knn.surely_below(edge, 0.5));
  EXPECT_DOUBLE_EQ(knn.posterior(edge), 0.5);
  EXPECT_FALSE(knn.surely_below(inside, 0.5));
  EXPECT_TRUE(knn.surely_below(edge, 0.75));  // 2 LC- within 1.2 of it hold 1 LC+ (10)
  EXPECT_FALSE(knn.surely_below(far, 0.0));
  // Fewer rows than k: the posterior divides by the row count, no shortcut.
  const KnnClassifier few(FeatureMatrix{.dim = 1, .values = {0, 1, 2}}, {0, 0, 0}, 4);
  EXPECT_FALSE(few.surely_below(far, 0.5));
  const std::vector<double> wrong = {0.1, 0.2};
  EXPECT_THROW(knn.surely_below(wrong, 0.5), std::invalid_argument);
}

TEST(KnnClassifier, SurelyBelowOnlyWherePosteriorIsBelowTheCutEvenWithTies) {
  // Rows on a coarse grid in 3-D, each point many times with random labels: distances tie
  // everywhere, so which of the tied rows the tree keeps decides the posterior (session 10:
  // the shortcut must hold for any choice among them).
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> cell(-2, 2);
  std::bernoulli_distribution lc_positive(0.2);
  FeatureMatrix m{.dim = 3, .values = {}};
  std::vector<std::uint8_t> labels;
  for (int r = 0; r < 4000; ++r) {
    for (int c = 0; c < 3; ++c) m.values.push_back(0.5 * cell(rng));
    labels.push_back(lc_positive(rng) ? 1 : 0);
  }
  // One region mostly LC+, so that posteriors reach every value.
  for (std::size_t r = 0; r < labels.size(); ++r) {
    if (m.row(r)[0] > 0.6 && m.row(r)[1] > 0.6) labels[r] = lc_positive(rng) ? 0 : 1;
  }
  const KnnClassifier knn(m, labels, 16);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  std::size_t decided = 0;
  std::size_t above = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<double> q(3);
    for (double& x : q) x = trial % 2 == 0 ? 0.5 * cell(rng) : u(rng);
    const double p = knn.posterior(q);
    for (const double cut : {0.5, 0.8}) {
      const bool below = knn.surely_below(q, cut);
      if (below) {
        EXPECT_LT(p, cut) << "trial " << trial;
        // The most LC+ any exact 16 nearest can hold, whichever rows at the 16th distance are
        // taken: all rows closer, then LC+ ones first among those tied with it.
        const double last = brute_force(m, q, 16).back().distance_sq;
        std::size_t closer = 0;
        std::size_t closer_lc_plus = 0;
        std::size_t tied_lc_plus = 0;
        for (std::size_t r = 0; r < m.rows(); ++r) {
          double d = 0.0;
          for (std::size_t c = 0; c < 3; ++c) d += (m.row(r)[c] - q[c]) * (m.row(r)[c] - q[c]);
          closer += d < last;
          closer_lc_plus += d < last && labels[r];
          tied_lc_plus += d == last && labels[r];
        }
        const std::size_t most = closer_lc_plus + std::min(tied_lc_plus, 16 - closer);
        EXPECT_LT(double(most) / 16.0, cut) << "trial " << trial;
      }
      decided += below;
      above += p >= cut;
    }
  }
  EXPECT_GT(decided, 2000u);  // the shortcut does decide
  EXPECT_GT(above, 100u);     // and the data has queries it must not decide
}

TEST(KnnClassifier, StaysValidAfterMove) {
  FeatureMatrix m{.dim = 1, .values = {0, 1, 2}};
  KnnClassifier a(m, {1, 1, 0}, 2);
  const KnnClassifier b = std::move(a);
  const std::vector<double> q = {0.4};
  EXPECT_DOUBLE_EQ(b.posterior(q), 1.0);
}

}  // namespace
}  // namespace rfidslam::fingerprints
