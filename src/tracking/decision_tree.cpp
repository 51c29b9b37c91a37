#include "rfidslam/tracking/decision_tree.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "rfidslam/core/errors.hpp"

namespace rfidslam::tracking {
namespace {

struct Weights {
  double positive = 0.0;
  double negative = 0.0;
  double total() const { return positive + negative; }
};

Weights weights_of(const Dataset& data, std::span<const std::size_t> indices,
                   double positive_weight) {
  Weights w;
  for (std::size_t i : indices) {
    (data.labels[i] != 0 ? w.positive : w.negative) += data.labels[i] != 0 ? positive_weight : 1.0;
  }
  return w;
}

double weighted_gini(const Weights& w) { return w.total() * gini(w.positive, w.negative); }

// Best split of the samples `indices` (sorted copy per feature): the threshold between two
// distinct neighbouring values that minimises the summed weighted Gini impurity of the children.
Split find_split(const Dataset& data, std::span<const std::size_t> indices,
                 std::size_t min_samples_leaf, double positive_weight) {
  Split best;
  best.impurity = std::numeric_limits<double>::infinity();
  const Weights all = weights_of(data, indices, positive_weight);
  std::vector<std::size_t> order(indices.begin(), indices.end());
  const std::size_t n = order.size();
  const auto stride = static_cast<std::size_t>(data.feature_count);
  for (int f = 0; f < data.feature_count; ++f) {
    const auto value = [&](std::size_t i) { return data.features[i * stride + static_cast<std::size_t>(f)]; };
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return value(a) < value(b); });
    Weights left;
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const std::size_t i = order[k];
      (data.labels[i] != 0 ? left.positive : left.negative) +=
          data.labels[i] != 0 ? positive_weight : 1.0;
      const std::size_t left_count = k + 1;
      if (left_count < min_samples_leaf || n - left_count < min_samples_leaf) continue;
      const double v = value(i);
      const double next = value(order[k + 1]);
      if (!(v < next)) continue;  // no threshold separates equal values
      const Weights right{all.positive - left.positive, all.negative - left.negative};
      const double impurity = weighted_gini(left) + weighted_gini(right);
      if (impurity < best.impurity) {
        best.feature = f;
        best.impurity = impurity;
        // Midpoint; fall back to v when the midpoint rounds onto next.
        const double mid = v + 0.5 * (next - v);
        best.threshold = mid < next ? mid : v;
      }
    }
  }
  if (best.feature < 0) best.impurity = weighted_gini(all);
  return best;
}

class TreeBuilder {
 public:
  TreeBuilder(const Dataset& data, const TreeConfig& config) : data_(data), config_(config) {}

  std::vector<TreeNode> build() {
    std::vector<std::size_t> indices(data_.size());
    std::iota(indices.begin(), indices.end(), std::size_t{0});
    grow(indices, 0);
    return std::move(nodes_);
  }

 private:
  int grow(std::vector<std::size_t>& indices, int depth) {
    const Weights w = weights_of(data_, indices, config_.positive_weight);
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back(TreeNode{.positive_weight = w.positive, .negative_weight = w.negative});
    const bool pure = w.positive == 0.0 || w.negative == 0.0;
    if (pure || depth >= config_.max_depth || indices.size() < 2 * config_.min_samples_leaf) {
      return id;
    }
    const Split split =
        find_split(data_, indices, config_.min_samples_leaf, config_.positive_weight);
    // Split only when it lowers the impurity (relative tolerance against rounding).
    if (split.feature < 0 || !(split.impurity < weighted_gini(w) * (1.0 - 1e-12))) return id;
    std::vector<std::size_t> left;
    std::vector<std::size_t> right;
    const auto stride = static_cast<std::size_t>(data_.feature_count);
    for (std::size_t i : indices) {
      const double v = data_.features[i * stride + static_cast<std::size_t>(split.feature)];
      (v <= split.threshold ? left : right).push_back(i);
    }
    indices.clear();
    indices.shrink_to_fit();
    const int l = grow(left, depth + 1);
    const int r = grow(right, depth + 1);
    nodes_[static_cast<std::size_t>(id)].feature = split.feature;
    nodes_[static_cast<std::size_t>(id)].threshold = split.threshold;
    nodes_[static_cast<std::size_t>(id)].left = l;
    nodes_[static_cast<std::size_t>(id)].right = r;
    return id;
  }

  const Dataset& data_;
  const TreeConfig& config_;
  std::vector<TreeNode> nodes_;
};

// Weighted misclassification of a node turned into a leaf that predicts p > 0.5.
double leaf_error(const TreeNode& n) {
  return n.probability() > 0.5 ? n.negative_weight : n.positive_weight;
}

// Per node: error of its (current) subtree and its leaf count, under the collapse flags.
struct SubtreeCost {
  double error = 0.0;
  std::size_t leaves = 0;
};

SubtreeCost subtree_costs(const std::vector<TreeNode>& nodes, const std::vector<bool>& collapsed,
                          int id, std::vector<SubtreeCost>& out) {
  const TreeNode& n = nodes[static_cast<std::size_t>(id)];
  SubtreeCost c;
  if (n.is_leaf() || collapsed[static_cast<std::size_t>(id)]) {
    c = {leaf_error(n), 1};
  } else {
    const SubtreeCost l = subtree_costs(nodes, collapsed, n.left, out);
    const SubtreeCost r = subtree_costs(nodes, collapsed, n.right, out);
    c = {l.error + r.error, l.leaves + r.leaves};
  }
  out[static_cast<std::size_t>(id)] = c;
  return c;
}

// One weakest-link step: the smallest g(t) = (R(t) - R(T_t)) / (|T_t| - 1) over internal
// nodes, in units of total weight, and the nodes that attain it. Empty when the root is a leaf.
std::pair<double, std::vector<int>> weakest_links(const std::vector<TreeNode>& nodes,
                                                  const std::vector<bool>& collapsed) {
  std::vector<SubtreeCost> costs(nodes.size());
  subtree_costs(nodes, collapsed, 0, costs);
  const double total = nodes[0].positive_weight + nodes[0].negative_weight;
  double best = std::numeric_limits<double>::infinity();
  std::vector<int> links;
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const int id = stack.back();
    stack.pop_back();
    const TreeNode& n = nodes[static_cast<std::size_t>(id)];
    if (n.is_leaf() || collapsed[static_cast<std::size_t>(id)]) continue;
    const SubtreeCost& c = costs[static_cast<std::size_t>(id)];
    const double g = (leaf_error(n) - c.error) / total / static_cast<double>(c.leaves - 1);
    if (g < best - 1e-15) {
      best = g;
      links.assign(1, id);
    } else if (std::abs(g - best) <= 1e-15) {
      links.push_back(id);
    }
    stack.push_back(n.left);
    stack.push_back(n.right);
  }
  return {best, links};
}

// Copies the reachable nodes, turning collapsed ones into leaves, renumbered depth-first.
std::vector<TreeNode> compact(const std::vector<TreeNode>& nodes, const std::vector<bool>& collapsed) {
  std::vector<TreeNode> out;
  const auto copy = [&](const auto& self, int id) -> int {
    TreeNode n = nodes[static_cast<std::size_t>(id)];
    const int new_id = static_cast<int>(out.size());
    out.push_back(n);
    if (n.is_leaf() || collapsed[static_cast<std::size_t>(id)]) {
      out.back().feature = -1;
      out.back().threshold = 0.0;
      out.back().left = out.back().right = -1;
      return new_id;
    }
    const int l = self(self, n.left);
    const int r = self(self, n.right);
    out[static_cast<std::size_t>(new_id)].left = l;
    out[static_cast<std::size_t>(new_id)].right = r;
    return new_id;
  };
  copy(copy, 0);
  return out;
}

}  // namespace

void Dataset::add(std::span<const double> x, bool label) {
  if (feature_count <= 0 || x.size() != static_cast<std::size_t>(feature_count)) {
    throw std::invalid_argument("Dataset::add: sample has " + std::to_string(x.size()) +
                                " values, the dataset " + std::to_string(feature_count));
  }
  features.insert(features.end(), x.begin(), x.end());
  labels.push_back(label ? 1 : 0);
}

void Dataset::append(const Dataset& other) {
  if (other.feature_count != feature_count) {
    throw std::invalid_argument("Dataset::append: feature counts differ");
  }
  features.insert(features.end(), other.features.begin(), other.features.end());
  labels.insert(labels.end(), other.labels.begin(), other.labels.end());
}

void TreeConfig::validate() const {
  if (max_depth < 0) throw ConfigError("TreeConfig.max_depth must be >= 0");
  if (min_samples_leaf < 1) throw ConfigError("TreeConfig.min_samples_leaf must be >= 1");
  if (!(ccp_alpha >= 0.0) || !std::isfinite(ccp_alpha)) {
    throw ConfigError("TreeConfig.ccp_alpha must be finite and >= 0");
  }
  if (!(positive_weight > 0.0) || !std::isfinite(positive_weight)) {
    throw ConfigError("TreeConfig.positive_weight must be finite and > 0");
  }
}

double gini(double positive_weight, double negative_weight) {
  const double total = positive_weight + negative_weight;
  if (total <= 0.0) return 0.0;
  const double p = positive_weight / total;
  return 2.0 * p * (1.0 - p);  // = 1 - p^2 - (1 - p)^2
}

Split best_split(const Dataset& data, std::size_t min_samples_leaf, double positive_weight) {
  std::vector<std::size_t> indices(data.size());
  std::iota(indices.begin(), indices.end(), std::size_t{0});
  return find_split(data, indices, std::max<std::size_t>(1, min_samples_leaf), positive_weight);
}

DecisionTree::DecisionTree(std::vector<TreeNode> nodes, int feature_count)
    : nodes_(std::move(nodes)), feature_count_(feature_count) {
  if (nodes_.empty()) throw std::invalid_argument("DecisionTree: no nodes");
  if (feature_count_ <= 0) throw std::invalid_argument("DecisionTree: feature_count must be > 0");
  const int n = static_cast<int>(nodes_.size());
  std::vector<int> parents(nodes_.size(), 0);
  for (int i = 0; i < n; ++i) {
    const TreeNode& node = nodes_[static_cast<std::size_t>(i)];
    const std::string where = "DecisionTree: node " + std::to_string(i) + ": ";
    if (!(node.positive_weight >= 0.0) || !(node.negative_weight >= 0.0)) {
      throw std::invalid_argument(where + "negative or NaN class weight");
    }
    if (node.is_leaf()) continue;
    if (node.feature >= feature_count_) throw std::invalid_argument(where + "feature out of range");
    if (!std::isfinite(node.threshold)) throw std::invalid_argument(where + "threshold not finite");
    for (int child : {node.left, node.right}) {
      // Children after their parent rules out cycles; one parent each rules out sharing.
      if (child <= i || child >= n) throw std::invalid_argument(where + "child index out of range");
      if (++parents[static_cast<std::size_t>(child)] > 1) {
        throw std::invalid_argument(where + "child " + std::to_string(child) + " has two parents");
      }
    }
  }
  for (int i = 1; i < n; ++i) {
    if (parents[static_cast<std::size_t>(i)] == 0) {
      throw std::invalid_argument("DecisionTree: node " + std::to_string(i) + " is unreachable");
    }
  }
}

DecisionTree DecisionTree::train(const Dataset& data, const TreeConfig& config) {
  config.validate();
  if (data.size() == 0) throw std::invalid_argument("DecisionTree::train: empty dataset");
  if (data.features.size() != data.size() * static_cast<std::size_t>(data.feature_count)) {
    throw std::invalid_argument("DecisionTree::train: features and labels differ in size");
  }
  DecisionTree tree(TreeBuilder(data, config).build(), data.feature_count);
  return config.ccp_alpha > 0.0 ? tree.pruned(config.ccp_alpha) : tree;
}

double DecisionTree::probability(std::span<const double> x) const {
  if (nodes_.empty()) throw std::logic_error("DecisionTree::probability: empty tree");
  if (x.size() != static_cast<std::size_t>(feature_count_)) {
    throw std::invalid_argument("DecisionTree::probability: wrong feature count");
  }
  const TreeNode* n = &nodes_[0];
  while (!n->is_leaf()) {
    const int next = x[static_cast<std::size_t>(n->feature)] <= n->threshold ? n->left : n->right;
    n = &nodes_[static_cast<std::size_t>(next)];
  }
  return n->probability();
}

DecisionTree DecisionTree::pruned(double alpha) const {
  if (nodes_.empty()) return *this;
  std::vector<bool> collapsed(nodes_.size(), false);
  for (;;) {
    const auto [g, links] = weakest_links(nodes_, collapsed);
    if (links.empty() || g > alpha) break;
    for (int id : links) collapsed[static_cast<std::size_t>(id)] = true;
  }
  return DecisionTree(compact(nodes_, collapsed), feature_count_);
}

std::vector<double> DecisionTree::pruning_alphas() const {
  std::vector<double> alphas{0.0};
  if (nodes_.empty()) return alphas;
  std::vector<bool> collapsed(nodes_.size(), false);
  for (;;) {
    const auto [g, links] = weakest_links(nodes_, collapsed);
    if (links.empty()) break;
    const double a = std::max(alphas.back(), g);
    if (a > alphas.back()) alphas.push_back(a);
    for (int id : links) collapsed[static_cast<std::size_t>(id)] = true;
  }
  return alphas;
}

std::size_t DecisionTree::leaf_count() const {
  return static_cast<std::size_t>(
      std::count_if(nodes_.begin(), nodes_.end(), [](const TreeNode& n) { return n.is_leaf(); }));
}

int DecisionTree::depth() const {
  if (nodes_.empty()) return 0;
  std::vector<int> depth(nodes_.size(), 0);
  int deepest = 0;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {  // parents come before children
    deepest = std::max(deepest, depth[i]);
    if (!nodes_[i].is_leaf()) {
      depth[static_cast<std::size_t>(nodes_[i].left)] = depth[i] + 1;
      depth[static_cast<std::size_t>(nodes_[i].right)] = depth[i] + 1;
    }
  }
  return deepest;
}

double ClassificationStats::precision() const {
  const std::size_t predicted = true_positive + false_positive;
  return predicted == 0 ? std::nan("") : static_cast<double>(true_positive) / static_cast<double>(predicted);
}

double ClassificationStats::recall() const {
  const std::size_t actual = true_positive + false_negative;
  return actual == 0 ? std::nan("") : static_cast<double>(true_positive) / static_cast<double>(actual);
}

double ClassificationStats::f1() const {
  const double p = precision();
  const double r = recall();
  if (!std::isfinite(p) || !std::isfinite(r) || p + r == 0.0) return 0.0;
  return 2.0 * p * r / (p + r);
}

double ClassificationStats::accuracy() const {
  const std::size_t total = true_positive + false_positive + true_negative + false_negative;
  return total == 0 ? std::nan("")
                    : static_cast<double>(true_positive + true_negative) / static_cast<double>(total);
}

void ClassificationStats::add(bool predicted, bool actual) {
  if (predicted) {
    ++(actual ? true_positive : false_positive);
  } else {
    ++(actual ? false_negative : true_negative);
  }
}

}  // namespace rfidslam::tracking
