// A binary CART classification tree (Breiman et al., "Classification and Regression Trees",
// 1984): Gini-impurity splits on one feature at a time, and minimal cost-complexity pruning
// (weakest-link). Kleiner et al. (IROS 2006, Sec. IV) learn their slip detector as such a tree.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace rfidslam::tracking {

/// Labelled samples: `feature_count` values per sample, stored row by row.
struct Dataset {
  int feature_count = 0;
  std::vector<double> features;       ///< size = samples * feature_count
  std::vector<std::uint8_t> labels;   ///< 1 = positive (slip), 0 = negative

  std::size_t size() const { return labels.size(); }
  std::span<const double> row(std::size_t i) const {
    return {features.data() + i * static_cast<std::size_t>(feature_count),
            static_cast<std::size_t>(feature_count)};
  }
  /// Appends one sample; throws std::invalid_argument if x has the wrong size.
  void add(std::span<const double> x, bool label);
  /// Appends every sample of another dataset with the same feature count.
  void append(const Dataset& other);
};

/// Growth limits and pruning of a tree.
struct TreeConfig {
  int max_depth = 12;                ///< root has depth 0
  std::size_t min_samples_leaf = 5;  ///< no split leaves fewer samples on a side
  double ccp_alpha = 0.0;            ///< cost-complexity parameter; 0 = no pruning
  double positive_weight = 1.0;      ///< weight of a positive sample (class imbalance)
  /// Throws ConfigError naming the bad field.
  void validate() const;
};

/// One node. A leaf has feature == -1.
struct TreeNode {
  int feature = -1;           ///< feature index of the split, -1 for a leaf
  double threshold = 0.0;     ///< samples with x[feature] <= threshold go left
  int left = -1;              ///< child index (split nodes only)
  int right = -1;
  double positive_weight = 0.0;  ///< summed weight of positive training samples here
  double negative_weight = 0.0;  ///< summed weight of negative training samples here

  bool is_leaf() const { return feature < 0; }
  /// Weighted share of positives, the node's probability of the positive class.
  double probability() const {
    const double total = positive_weight + negative_weight;
    return total > 0.0 ? positive_weight / total : 0.0;
  }
};

/// A trained tree; node 0 is the root. Immutable once built.
class DecisionTree {
 public:
  DecisionTree() = default;
  /// Checks the structure (children in range, acyclic, every node reachable, features in
  /// range); throws std::invalid_argument saying what is wrong.
  DecisionTree(std::vector<TreeNode> nodes, int feature_count);

  /// Grows a tree on `data` (Gini splits), then prunes it with config.ccp_alpha.
  /// Throws std::invalid_argument for an empty dataset.
  static DecisionTree train(const Dataset& data, const TreeConfig& config);

  /// Probability of the positive class at the leaf x falls into.
  double probability(std::span<const double> x) const;
  bool classify(std::span<const double> x) const { return probability(x) > 0.5; }

  /// The minimal cost-complexity subtree for alpha (cost = weighted training
  /// misclassification / total weight + alpha * leaves).
  DecisionTree pruned(double alpha) const;
  /// The alphas at which weakest-link pruning removes a subtree, increasing, starting at 0.
  std::vector<double> pruning_alphas() const;

  const std::vector<TreeNode>& nodes() const { return nodes_; }
  int feature_count() const { return feature_count_; }
  std::size_t leaf_count() const;
  int depth() const;
  bool empty() const { return nodes_.empty(); }

 private:
  std::vector<TreeNode> nodes_;
  int feature_count_ = 0;
};

/// Weighted Gini impurity 1 - p^2 - (1-p)^2 of a node with these class weights.
double gini(double positive_weight, double negative_weight);

/// The best root split of `data` found by the tree learner: feature, threshold and the summed
/// weighted child impurity (weight * gini, left + right). feature = -1 when no split is valid.
struct Split {
  int feature = -1;
  double threshold = 0.0;
  double impurity = 0.0;
};
Split best_split(const Dataset& data, std::size_t min_samples_leaf, double positive_weight = 1.0);

/// Precision, recall and counts of a binary classifier on labelled samples.
struct ClassificationStats {
  std::size_t true_positive = 0;
  std::size_t false_positive = 0;
  std::size_t true_negative = 0;
  std::size_t false_negative = 0;
  double precision() const;  ///< tp / (tp + fp), NaN without positive predictions
  double recall() const;     ///< tp / (tp + fn), NaN without positive samples
  double f1() const;
  double accuracy() const;
  void add(bool predicted, bool actual);
};

}  // namespace rfidslam::tracking
