#include "rfidslam/tracking/decision_tree.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <random>

#include "test_support.hpp"

namespace rfidslam::tracking {
namespace {

Dataset random_dataset(std::mt19937_64& rng, std::size_t n, int features, int levels) {
  Dataset d{.feature_count = features};
  std::uniform_int_distribution<int> value(0, levels - 1);  // few levels: many ties
  std::bernoulli_distribution label(0.4);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> x;
    for (int f = 0; f < features; ++f) x.push_back(0.5 * value(rng));
    d.add(x, label(rng));
  }
  return d;
}

// Every feature, every threshold between distinct values: the least summed weighted Gini.
double brute_force_best_impurity(const Dataset& d, std::size_t min_leaf, double w_pos) {
  double best = std::numeric_limits<double>::infinity();
  for (int f = 0; f < d.feature_count; ++f) {
    std::vector<double> values;
    for (std::size_t i = 0; i < d.size(); ++i) values.push_back(d.row(i)[static_cast<std::size_t>(f)]);
    std::sort(values.begin(), values.end());
    for (std::size_t k = 0; k + 1 < values.size(); ++k) {
      if (!(values[k] < values[k + 1])) continue;
      const double t = 0.5 * (values[k] + values[k + 1]);
      double lp = 0, ln = 0, rp = 0, rn = 0;
      std::size_t left = 0;
      for (std::size_t i = 0; i < d.size(); ++i) {
        const bool pos = d.labels[i] != 0;
        if (d.row(i)[static_cast<std::size_t>(f)] <= t) {
          ++left;
          (pos ? lp : ln) += pos ? w_pos : 1.0;
        } else {
          (pos ? rp : rn) += pos ? w_pos : 1.0;
        }
      }
      if (left < min_leaf || d.size() - left < min_leaf) continue;
      best = std::min(best, (lp + ln) * gini(lp, ln) + (rp + rn) * gini(rp, rn));
    }
  }
  return best;
}

TEST(DecisionTree, GiniOfPureAndMixedNodes) {
  EXPECT_DOUBLE_EQ(gini(5, 0), 0.0);
  EXPECT_DOUBLE_EQ(gini(0, 5), 0.0);
  EXPECT_DOUBLE_EQ(gini(3, 3), 0.5);
  EXPECT_DOUBLE_EQ(gini(1, 3), 2.0 * 0.25 * 0.75);
}

TEST(DecisionTree, BestSplitMatchesBruteForceSearch) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Dataset d = random_dataset(rng, 5 + trial % 30, 1 + trial % 4, 2 + trial % 7);
    const std::size_t min_leaf = 1 + static_cast<std::size_t>(trial % 3);
    const double w = trial % 2 == 0 ? 1.0 : 2.5;
    const Split s = best_split(d, min_leaf, w);
    const double oracle = brute_force_best_impurity(d, min_leaf, w);
    if (!std::isfinite(oracle)) {
      EXPECT_EQ(s.feature, -1) << "trial " << trial;
      continue;
    }
    ASSERT_GE(s.feature, 0) << "trial " << trial;
    EXPECT_NEAR(s.impurity, oracle, 1e-9) << "trial " << trial;
  }
}

TEST(DecisionTree, LearnsAnAxisAlignedBoxExactly) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Dataset d{.feature_count = 2};
  for (int i = 0; i < 2000; ++i) {
    const double x = u(rng), y = u(rng);
    d.add(std::vector<double>{x, y}, x > 0.2 && y < -0.3);
  }
  const DecisionTree tree = DecisionTree::train(d, TreeConfig{.min_samples_leaf = 1});
  for (std::size_t i = 0; i < d.size(); ++i) EXPECT_EQ(tree.classify(d.row(i)), d.labels[i] != 0);
  EXPECT_LE(tree.leaf_count(), 6u);
}

// Cost R(T) + alpha |leaves(T)| of a tree, R in units of the root's weight.
double cost_complexity(const DecisionTree& tree, double alpha) {
  const double total = tree.nodes()[0].positive_weight + tree.nodes()[0].negative_weight;
  double error = 0.0;
  for (const TreeNode& n : tree.nodes()) {
    if (n.is_leaf()) error += n.probability() > 0.5 ? n.negative_weight : n.positive_weight;
  }
  return error / total + alpha * static_cast<double>(tree.leaf_count());
}

// The optimal pruning by dynamic programming over all pruned subtrees.
double optimal_cost_complexity(const DecisionTree& tree, double alpha) {
  const auto& nodes = tree.nodes();
  const double total = nodes[0].positive_weight + nodes[0].negative_weight;
  const std::function<double(int)> best = [&](int id) {
    const TreeNode& n = nodes[static_cast<std::size_t>(id)];
    const double as_leaf = (n.probability() > 0.5 ? n.negative_weight : n.positive_weight) / total + alpha;
    if (n.is_leaf()) return as_leaf;
    return std::min(as_leaf, best(n.left) + best(n.right));
  };
  return best(0);
}

TEST(DecisionTree, PruningReachesTheOptimalCostComplexity) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    const Dataset d = random_dataset(rng, 200, 3, 8);
    const DecisionTree full = DecisionTree::train(d, TreeConfig{.max_depth = 6, .min_samples_leaf = 2});
    const std::vector<double> alphas = full.pruning_alphas();
    ASSERT_TRUE(std::is_sorted(alphas.begin(), alphas.end()));
    std::size_t previous_leaves = full.leaf_count() + 1;
    for (double alpha : {0.0, 0.001, 0.005, 0.01, 0.03, 0.1}) {
      const DecisionTree p = full.pruned(alpha);
      EXPECT_NEAR(cost_complexity(p, alpha), optimal_cost_complexity(full, alpha), 1e-12)
          << "trial " << trial << " alpha " << alpha;
      EXPECT_LE(p.leaf_count(), previous_leaves);
      previous_leaves = p.leaf_count();
    }
    EXPECT_EQ(full.pruned(alphas.back() + 1e-9).leaf_count(), 1u);
  }
}

TEST(DecisionTree, ConstructorRejectsMalformedTrees) {
  TreeNode split{.feature = 0, .threshold = 0.5, .left = 1, .right = 2};
  TreeNode leaf{};
  EXPECT_NO_THROW(DecisionTree({split, leaf, leaf}, 1));
  EXPECT_THROW(DecisionTree({split, leaf}, 1), std::invalid_argument);           // child missing
  EXPECT_THROW(DecisionTree({split, leaf, leaf, leaf}, 1), std::invalid_argument);  // unreachable
  TreeNode loop = split;
  loop.left = 0;
  EXPECT_THROW(DecisionTree({loop, leaf, leaf}, 1), std::invalid_argument);
  EXPECT_THROW(DecisionTree({split, leaf, leaf}, 0), std::invalid_argument);
  TreeNode bad_feature = split;
  bad_feature.feature = 3;
  EXPECT_THROW(DecisionTree({bad_feature, leaf, leaf}, 2), std::invalid_argument);
}

TEST(DecisionTree, PrecisionAndRecall) {
  ClassificationStats s;
  s.add(true, true);
  s.add(true, false);
  s.add(false, true);
  s.add(false, true);
  s.add(false, false);
  EXPECT_DOUBLE_EQ(s.precision(), 0.5);
  EXPECT_DOUBLE_EQ(s.recall(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.accuracy(), 0.4);
  EXPECT_TRUE(std::isnan(ClassificationStats{}.precision()));
}

}  // namespace
}  // namespace rfidslam::tracking
