// Loop-closure candidates (travel rule, inverted index vs brute force) and screening.
#include "rfidslam/fingerprints/loop_closure.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "test_data.hpp"

namespace rfidslam::fingerprints {
namespace {

using testing::counts;
using testing::fingerprint;

std::vector<Fingerprint> tagged(
    const std::vector<std::pair<double, std::vector<std::uint64_t>>>& d) {
  std::vector<Fingerprint> out;
  for (const auto& [travel, tags] : d) {
    SparseCounts c;
    for (const auto t : tags) c.push_back({TagId{t}, 1.0});
    out.push_back(fingerprint(travel, 0.0, {c}));
  }
  return out;
}

/// n fingerprints `spacing_m` apart in travel, each antenna holding up to `draws` distinct
/// tags of 0..max_tag with weights uniform in [min_weight, 3].
std::vector<Fingerprint> random_fingerprints(std::uint64_t seed, int n, std::size_t antennas,
                                             std::uint64_t max_tag, int draws, double min_weight,
                                             double spacing_m) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::uint64_t> tag(0, max_tag);
  std::uniform_real_distribution<double> weight(min_weight, 3.0);
  std::vector<Fingerprint> f;
  for (int i = 0; i < n; ++i) {
    std::vector<SparseCounts> per_antenna(antennas);
    for (SparseCounts& c : per_antenna) {
      std::set<std::uint64_t> ids;
      for (int k = 0; k < draws; ++k) ids.insert(tag(rng));
      for (auto id : ids) c.push_back({TagId{id}, weight(rng)});
    }
    f.push_back(fingerprint(spacing_m * i, 0.0, per_antenna));
  }
  return f;
}

TEST(LoopHorizon, IsTheFirstFingerprintTooCloseInTravel) {
  const auto f = tagged({{0, {}}, {5, {}}, {19.9, {}}, {20, {}}, {25.5, {}}, {40, {}}});
  EXPECT_EQ(loop_horizon(f, 0, 20.0), 0u);
  EXPECT_EQ(loop_horizon(f, 3, 20.0), 1u);  // 20 - 0 >= 20
  EXPECT_EQ(loop_horizon(f, 4, 20.0), 2u);  // 25.5 - 5 >= 20, 25.5 - 19.9 < 20
  EXPECT_EQ(loop_horizon(f, 5, 20.0), 4u);
}

TEST(CandidatePairs, ExhaustiveIsEveryPairFarEnoughApart) {
  const auto f = tagged({{0, {1}}, {5, {2}}, {20, {3}}, {25.5, {4}}});
  const auto pairs = candidate_pairs(f, {});
  const std::vector<std::pair<std::size_t, std::size_t>> expected = {{2, 0}, {3, 0}, {3, 1}};
  EXPECT_EQ(pairs, expected);
}

TEST(TagIndex, RanksEarlierFingerprintsBySummedCosineByHand) {
  // One antenna, unit weights: cos(f4, f0) = 1, cos(f4, f1) = 2 / sqrt(6) = 0.816,
  // cos(f4, f2) = 1 / sqrt(3) = 0.577, f3 shares no tag.
  const auto f = tagged({{0, {1, 2, 3}}, {1, {2, 3}}, {2, {3}}, {3, {9}}, {30, {1, 2, 3}}});
  TagIndex index;
  for (std::size_t i = 0; i < 4; ++i) index.add(i, f[i]);
  EXPECT_EQ(index.postings(), 7u);
  const auto q = [](std::size_t count, std::size_t cap, double window) {
    return IndexQuery{.count = count, .max_posting = cap, .visit_window_m = window};
  };
  EXPECT_EQ(index.query(f[4], 4, q(2, 100, 0.0)), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(index.query(f[4], 4, q(10, 100, 0.0)), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(index.query(f[4], 1, q(10, 100, 0.0)), (std::vector<std::size_t>{0}));
  // One partner per visit: f1 lies 1 m of travel from f0 (taken first), f2 2 m.
  EXPECT_EQ(index.query(f[4], 4, q(10, 100, 1.5)), (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(index.query(f[4], 4, q(10, 100, 2.5)), (std::vector<std::size_t>{0}));
  // The gate: s >= 0.7 keeps f0 (1) and f1 (0.816), not f2 (0.577).
  IndexQuery gated = q(10, 100, 0.0);
  gated.min_score = 0.7;
  EXPECT_EQ(index.query(f[4], 4, gated), (std::vector<std::size_t>{0, 1}));
  // Only the latest posting per tag below the horizon: tag 1 -> f0, tag 2 -> f1, tag 3 -> f2,
  // so the scores are 1/3, 1/sqrt(6) = 0.408 and 1/sqrt(3) = 0.577.
  EXPECT_EQ(index.query(f[4], 4, q(2, 1, 0.0)), (std::vector<std::size_t>{1, 2}));
  EXPECT_THROW(index.add(2, f[2]), std::invalid_argument);
}

TEST(TagIndex, MinWeightSkipsFaintEntriesOnBothSides) {
  // f0 = (tag 1: 3, tag 2: 1): weights / norm 0.949 and 0.316; at min_weight 0.5 tag 2 is not
  // posted, and a query's faint entries are not looked up.
  const std::vector<Fingerprint> f = {fingerprint(0, 0, {counts({{1, 3.0}, {2, 1.0}})}),
                                      fingerprint(1, 0, {counts({{2, 1.0}})})};
  const IndexQuery q{.count = 2, .max_posting = 100, .visit_window_m = 0.0};
  TagIndex exact;
  TagIndex pruned(0.5);
  for (std::size_t i = 0; i < f.size(); ++i) {
    exact.add(i, f[i]);
    pruned.add(i, f[i]);
  }
  EXPECT_EQ(exact.postings(), 3u);
  EXPECT_EQ(pruned.postings(), 2u);  // f0's tag 2 skipped; f1's tag 2 has weight 1
  const Fingerprint only_2 = fingerprint(30, 0, {counts({{2, 1.0}})});
  EXPECT_EQ(exact.query(only_2, 2, q), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(pruned.query(only_2, 2, q), (std::vector<std::size_t>{1}));
  // Query (tag 1: 1, tag 2: 3): tag 1 (0.316) is faint, so f0 is not found through it.
  const Fingerprint faint_1 = fingerprint(30, 0, {counts({{1, 1.0}, {2, 3.0}})});
  EXPECT_EQ(exact.query(faint_1, 2, q), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(pruned.query(faint_1, 2, q), (std::vector<std::size_t>{1}));
  EXPECT_THROW(TagIndex(-1.0), std::invalid_argument);
}

TEST(TagIndex, MatchesTagsOnlyOnTheSameAntenna) {
  TagIndex index;
  index.add(0, fingerprint(0, 0, {counts({{5, 1.0}}), {}}));  // tag 5 on antenna 0
  index.add(1, fingerprint(1, 0, {{}, counts({{5, 1.0}})}));  // tag 5 on antenna 1
  index.add(2, fingerprint(2, 0, {counts({{5, 1.0}}), counts({{5, 1.0}})}));
  const IndexQuery q{.count = 1, .max_posting = 100, .visit_window_m = 0.0};
  const Fingerprint only_0 = fingerprint(30, 0, {counts({{5, 2.0}}), {}});
  EXPECT_EQ(index.query(only_0, 3, {.count = 3, .max_posting = 100, .visit_window_m = 0.0}),
            (std::vector<std::size_t>{0, 2}));
  // Both antennas agree only with f2: score 2 against 1 for f0 and f1.
  const Fingerprint both = fingerprint(30, 0, {counts({{5, 1.0}}), counts({{5, 3.0}})});
  EXPECT_EQ(index.query(both, 3, q), (std::vector<std::size_t>{2}));
}

TEST(TagIndex, FindsEveryListAmongManyTagsIncludingTheExtremeIds) {
  // Session 10: the tag -> list map is open addressing, grown from 16 slots; ids 0 and 2^64 - 1
  // and ids that differ only in their high bits are tags like any other.
  std::vector<std::uint64_t> ids = {0, ~std::uint64_t{0}, std::uint64_t{1} << 63};
  for (std::uint64_t k = 1; k < 3000; ++k) ids.push_back(k * 0x100000000ull + (k % 7));
  TagIndex index;
  for (std::size_t n = 0; n < ids.size(); ++n) {
    index.add(n, fingerprint(double(n), 0, {counts({{ids[n], 1.0}})}));
  }
  const IndexQuery q{.count = 1, .max_posting = 100, .visit_window_m = 0.0};
  for (std::size_t n = 0; n < ids.size(); n += 7) {
    const Fingerprint f = fingerprint(1e6, 0, {counts({{ids[n], 2.0}})});
    EXPECT_EQ(index.query(f, ids.size(), q), (std::vector<std::size_t>{n})) << n;
  }
  const Fingerprint unknown = fingerprint(1e6, 0, {counts({{12345, 1.0}})});
  EXPECT_TRUE(index.query(unknown, ids.size(), q).empty());
}

TEST(TagIndex, MatchesBruteForceGreedyBySummedCosine) {
  const std::vector<Fingerprint> f = random_fingerprints(3, 300, 2, 60, 6, 0.2, 0.5);
  // Without and with a gate (session 8: gated scores are set aside before the sort).
  for (const double gate : {0.0, 0.5}) {
    const IndexQuery q{.count = 5, .max_posting = 100000, .visit_window_m = 1.2, .min_score = gate};
    TagIndex index;
    std::size_t compared = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const std::size_t horizon = loop_horizon(f, i, 20.0);
      std::vector<std::pair<double, std::size_t>> brute;  // (-score, j)
      for (std::size_t j = 0; j < horizon; ++j) {
        double score = 0.0;
        for (std::size_t a = 0; a < 2; ++a)
          score += cosine_similarity(f[i].antennas[a], f[j].antennas[a]);
        if (score > 0.0 && score >= gate) brute.emplace_back(-score, j);
      }
      std::sort(brute.begin(), brute.end());
      std::vector<std::size_t> expected;
      for (const auto& b : brute) {
        if (expected.size() == q.count) break;
        const bool apart = std::all_of(expected.begin(), expected.end(), [&](std::size_t o) {
          return std::abs(f[o].odometry.travel_m - f[b.second].odometry.travel_m) >=
                 q.visit_window_m;
        });
        if (apart) expected.push_back(b.second);
      }
      std::sort(expected.begin(), expected.end());
      compared += expected.size();
      EXPECT_EQ(index.query(f[i], horizon, q), expected) << "query " << i << " gate " << gate;
      index.add(i, f[i]);
    }
    EXPECT_GT(compared, gate > 0.0 ? 200u : 1000u);
  }
}

TEST(TagIndex, AddAllIsAddOneByOne) {
  // add_all builds each antenna's lists in its own task (session 8); the index must be the
  // one add() builds: same postings, same answers. Three antennas, faint entries skipped.
  const std::vector<Fingerprint> f = random_fingerprints(8, 400, 3, 50, 7, 0.1, 0.5);
  std::vector<std::size_t> posted;
  TagIndex one_by_one(0.2);
  for (std::size_t i = 0; i < f.size(); i += 2) {
    posted.push_back(i);
    one_by_one.add(i, f[i]);
  }
  TagIndex all(0.2);
  all.add_all(f, posted);
  EXPECT_EQ(all.size(), one_by_one.size());
  EXPECT_EQ(all.postings(), one_by_one.postings());
  const IndexQuery q{.count = 4, .max_posting = 20, .visit_window_m = 2.0, .min_score = 0.3};
  std::size_t found = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const std::size_t horizon = loop_horizon(f, i, 20.0);
    const auto expected = one_by_one.query(f[i], horizon, q);
    found += expected.size();
    EXPECT_EQ(all.query(f[i], horizon, q), expected) << "query " << i;
  }
  EXPECT_GT(found, 500u);
  TagIndex unordered;
  EXPECT_THROW(unordered.add_all(f, {3, 2}), std::invalid_argument);
  EXPECT_THROW(all.add_all(f, {4}), std::invalid_argument);  // not above every added index
}

TEST(TagIndex, ScratchCursorsAnswerAsAFreshScratchInAnyQueryOrder) {
  // A scratch keeps the previous query's list horizons and starts from them (session 9): the
  // answer must not depend on which query came before, near or far, earlier or later, with
  // the horizon moving forwards or backwards by a little or a lot, or the index growing.
  const std::vector<Fingerprint> f = random_fingerprints(11, 500, 2, 40, 8, 0.1, 0.25);
  std::mt19937_64 rng(12);
  std::vector<std::size_t> posted;
  for (std::size_t i = 0; i < f.size(); i += 2) posted.push_back(i);
  TagIndex index(0.15);
  index.add_all(f, posted);
  const IndexQuery q{.count = 4, .max_posting = 6, .visit_window_m = 2.0, .min_score = 0.2};
  std::vector<std::size_t> order;  // in order, then repeated, then back and forth at random
  for (std::size_t i = 0; i < f.size(); ++i) order.push_back(i);
  for (std::size_t i = 0; i < f.size(); ++i) order.push_back(i / 2);
  std::uniform_int_distribution<std::size_t> any(0, f.size() - 1);
  for (int k = 0; k < 600; ++k) {
    order.push_back(k % 3 == 0 || order.back() == 0 ? any(rng) : order.back() - 1);
  }
  TagIndex::Scratch shared;
  std::size_t found = 0;
  for (const std::size_t i : order) {
    const std::size_t horizon = loop_horizon(f, i, 20.0);
    TagIndex::Scratch fresh;
    const auto expected = index.query(f[i], horizon, q, fresh);
    found += expected.size();
    EXPECT_EQ(index.query(f[i], horizon, q, shared), expected) << "query " << i;
  }
  EXPECT_GT(found, 2000u);
  // The same scratch on a grown index: its cursors expire.
  TagIndex growing(0.15);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const std::size_t horizon = loop_horizon(f, i, 20.0);
    TagIndex::Scratch fresh;
    EXPECT_EQ(growing.query(f[i], horizon, q, shared), growing.query(f[i], horizon, q, fresh))
        << "growing, query " << i;
    if (i % 2 == 0) growing.add(i, f[i]);
  }
}

TEST(CandidatePairs, IndexBuiltOnceAnswersAsTheGrowingIndex) {
  // candidate_pairs builds one index over all fingerprints and queries in parallel; each query
  // must see exactly what the growing index of the online mode sees (postings capped at 3).
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<std::uint64_t> tag(0, 40);
  std::vector<Fingerprint> f;
  for (int i = 0; i < 2500; ++i) {
    std::set<std::uint64_t> ids;
    for (int k = 0; k < 5; ++k) ids.insert(tag(rng));
    SparseCounts c;
    for (auto id : ids) c.push_back({TagId{id}, 1.0});
    f.push_back(fingerprint(0.25 * i, 0.0, {c}));
  }
  for (const auto& [stride, coarse] : {std::pair<std::size_t, std::size_t>{1, 1}, {3, 1}, {1, 3}}) {
    const FingerprintConfig config{.search = CandidateSearch::kInvertedIndex,
                                   .index_candidates_per_query = 4,
                                   .index_max_posting = 3,
                                   .index_stride = stride,
                                   .index_coarse_stride = coarse};
    std::vector<std::pair<std::size_t, std::size_t>> growing;
    TagIndex index;
    for (std::size_t i = 0; i < f.size(); ++i) {
      for (const std::size_t j : candidate_partners(f, i, index, config)) {
        growing.emplace_back(i, j);
      }
      if (is_posted(i, config)) index.add(i, f[i]);
    }
    EXPECT_GT(growing.size(), 4000u / stride);
    for (const auto& [i, j] : growing) {
      EXPECT_EQ(i % stride, 0u);
      EXPECT_EQ(j % stride, 0u);
    }
    EXPECT_EQ(candidate_pairs(f, config), growing) << "stride " << stride << " coarse " << coarse;
  }
}

TEST(CandidatePairs, CoarseToFineRefinesEachPartnerToItsBestNeighbour) {
  // Tags 1-3 at 0-2 m, 10 at 20-23 m ... the query at 40 m sees {1, 2}: posted every 4th
  // fingerprint (0, 4, ...) is fingerprint 0 ({1}); its neighbours within 3 are 1 ({1, 2}, the
  // exact match) and 2, 3: the refined partner is 1.
  const auto f = tagged({{0.0, {1}},
                         {0.5, {1, 2}},
                         {1.0, {2, 3}},
                         {1.5, {3}},
                         {2.0, {9}},
                         {20, {10}},
                         {21, {10}},
                         {22, {10}},
                         {23, {10}},
                         {40, {1, 2}}});
  FingerprintConfig config{.search = CandidateSearch::kInvertedIndex, .index_coarse_stride = 4};
  EXPECT_TRUE(is_posted(0, config));
  EXPECT_FALSE(is_posted(1, config));
  EXPECT_NEAR(summed_cosine(f[9], f[1]), 1.0, 1e-12);
  EXPECT_EQ(refine_partners(f, 9, {0}, 5, config), (std::vector<std::size_t>{1}));
  EXPECT_EQ(refine_partners(f, 9, {0}, 1, config), (std::vector<std::size_t>{0}));  // horizon
  const auto pairs = candidate_pairs(f, config);
  EXPECT_NE(std::find(pairs.begin(), pairs.end(), std::pair<std::size_t, std::size_t>{9, 1}),
            pairs.end());
  config.index_coarse_stride = 1;
  EXPECT_EQ(refine_partners(f, 9, {0}, 5, config), (std::vector<std::size_t>{0}));
}

TEST(ScreenCandidates, KeepsTheBestWithinTheWindowByHand) {
  // Outgoing nodes at travel 20, 20.8, 21.6, 30, 30.5; node 4 has more tag ids than node 3.
  const auto f =
      tagged({{0, {1}}, {20, {1}}, {20.8, {1}}, {21.6, {1}}, {30, {1, 2}}, {30.5, {1, 2, 3}}});
  const std::vector<LoopCandidate> c = {
      {1, 0, 0.9}, {2, 0, 0.85}, {3, 0, 0.8}, {4, 0, 0.8125}, {5, 0, 0.8125}};
  const auto kept = screen_candidates(c, f, {});
  // 2 loses to 1, 3 loses to 2 (within 0.8 m), 5 beats 4 on tag count.
  const std::vector<LoopCandidate> expected = {{1, 0, 0.9}, {5, 0, 0.8125}};
  EXPECT_EQ(kept, expected);
  // Two candidates of the same outgoing node: the higher posterior survives.
  const std::vector<LoopCandidate> same = {{4, 0, 0.9}, {4, 1, 1.0}};
  EXPECT_EQ(screen_candidates(same, f, {}), (std::vector<LoopCandidate>{{4, 1, 1.0}}));
}

TEST(ScreenCandidates, BreaksPosteriorAndTagTiesByTheSummedCosine) {
  // Outgoing node 3 sees tags {1, 2}; of its equally certain partners, node 1 shares both.
  const auto f = tagged({{0, {1}}, {1, {1, 2}}, {2, {2}}, {30, {1, 2}}});
  const std::vector<LoopCandidate> c = {{3, 0, 1.0}, {3, 1, 1.0}, {3, 2, 1.0}};
  EXPECT_EQ(screen_candidates(c, f, {}), (std::vector<LoopCandidate>{{3, 1, 1.0}}));
}

TEST(SupportedCandidates, KeepsClosuresWithASequenceConsistentNeighbourByHand) {
  // First pass at travel 0, 2, 4, 8, 9 (odometric x = travel); the second pass returns over
  // it at travel 32, 34, 35, 38 (x = travel - 30).
  std::vector<Fingerprint> f;
  for (const double d : {0.0, 2.0, 4.0, 8.0, 9.0})
    f.push_back(fingerprint(d, 0.0, {}, Pose2(d, 0, 0)));
  for (const double d : {32.0, 34.0, 35.0, 38.0}) {
    f.push_back(fingerprint(d, 0.0, {}, Pose2(d - 30.0, 0, 0)));
  }
  // (5, 1) and (6, 2): both move 2 m along i and along j. (7, 3): 1 m along i from (6, 2) but
  // 4 m along j (and 3 vs 6 m from (5, 1)). (8, 4): no neighbour within 1-3 m agrees.
  const std::vector<LoopCandidate> c = {{5, 1, 1.0}, {6, 2, 1.0}, {7, 3, 1.0}, {8, 4, 1.0}};
  FingerprintConfig config;
  EXPECT_EQ(supported_candidates(c, f, config), c);  // support_min 0: the paper, all kept
  config.support_min = 1;
  EXPECT_EQ(supported_candidates(c, f, config),
            (std::vector<LoopCandidate>{{5, 1, 1.0}, {6, 2, 1.0}}));
  config.support_tolerance_m = 4.5;  // loose enough for (7, 3) and (8, 4) as well
  EXPECT_EQ(supported_candidates(c, f, config), c);
}

TEST(ClassifyPairs, KeepsPairsAtOrAboveThresholdOnly) {
  // One antenna; training: identical fingerprints (cos 1) positive, disjoint ones negative.
  FeatureMatrix m{.dim = 2, .values = {1, 0.5, 1, 0.6, 1, 0.7, 0, 0.5, 0, 0.6, 0, 0.7}};
  const FeatureScaler scaler(m);
  FeatureMatrix scaled = m;
  scaler.apply(scaled);
  const KnnClassifier knn(scaled, {1, 1, 1, 0, 0, 0}, 3);
  const auto f = tagged({{0, {1}}, {5, {2}}, {25, {1}}, {26, {3}}});
  const std::vector<std::pair<std::size_t, std::size_t>> pairs = {{2, 0}, {3, 0}, {3, 1}};
  const auto out = classify_pairs(f, pairs, LoopModel{scaler, knn}, {});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], (LoopCandidate{2, 0, 1.0}));
}

}  // namespace
}  // namespace rfidslam::fingerprints
