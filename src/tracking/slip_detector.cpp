#include "rfidslam/tracking/slip_detector.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "rfidslam/core/errors.hpp"

namespace rfidslam::tracking {
namespace {

constexpr std::string_view kMagic = "rfidslam-slip-model";
// Version 1: the encoders' four features; version 2 adds the IMU's two and all six over the
// long window (wheel_odometry.hpp).
constexpr std::string_view kFeatureNames = "dv_left dv_right dv_front dv_rear";
constexpr std::string_view kImuFeatureNames =
    "dv_left dv_right dv_front dv_rear side_residual turn_speed dv_left_long dv_right_long "
    "dv_front_long dv_rear_long side_residual_long turn_speed_long";

double same_side_difference(const SlipFeatures& f) {
  return std::max(std::abs(f[0]), std::abs(f[1]));
}

// Index of the truth state nearest in time to t, moving `hint` forward (t non-decreasing).
std::size_t nearest_truth(const std::vector<TruthState>& truth, double t, std::size_t hint) {
  while (hint + 1 < truth.size() &&
         std::abs(truth[hint + 1].t_s - t) <= std::abs(truth[hint].t_s - t)) {
    ++hint;
  }
  return hint;
}

Dataset pool(const std::vector<Dataset>& runs, std::size_t begin, std::size_t end) {
  Dataset all{.feature_count = kSlipFeatureCount};
  for (std::size_t i = begin; i < end; ++i) all.append(runs[i]);
  return all;
}

// The samples with the long window's features set to 0 (a tree never splits on them then).
Dataset short_window_only(const Dataset& data) {
  Dataset out = data;
  for (std::size_t i = 0; i < out.size(); ++i) {
    for (int f = kSlipFeaturesPerWindow; f < out.feature_count; ++f) {
      out.features[i * static_cast<std::size_t>(out.feature_count) + static_cast<std::size_t>(f)] = 0.0;
    }
  }
  return out;
}

double tree_f1(const DecisionTree& tree, const Dataset& data) {
  SlipModel model{.kind = SlipModel::Kind::kTree, .tree = tree};
  return evaluate_slip(model, data).f1();
}

// --- text form ---------------------------------------------------------------------------

std::string format_double(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return {buffer, result.ptr};
}

class ModelParser {
 public:
  ModelParser(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  // The next non-empty line split into words; fails at the end of the text.
  std::vector<std::string_view> line(std::string_view expecting) {
    while (pos_ < text_.size()) {
      const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
      std::string_view l = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++line_number_;
      std::vector<std::string_view> words;
      std::size_t i = 0;
      while (i < l.size()) {
        while (i < l.size() && std::isspace(static_cast<unsigned char>(l[i]))) ++i;
        const std::size_t start = i;
        while (i < l.size() && !std::isspace(static_cast<unsigned char>(l[i]))) ++i;
        if (i > start) words.push_back(l.substr(start, i - start));
      }
      if (!words.empty()) return words;
    }
    fail(expecting, "missing (file ends early)");
  }

  std::vector<std::string_view> keyed(std::string_view key, std::size_t values) {
    std::vector<std::string_view> w = line(key);
    if (w[0] != key) fail(key, "expected '" + std::string(key) + "', found '" + std::string(w[0]) + "'");
    if (w.size() != values + 1) fail(key, "expected " + std::to_string(values) + " value(s)");
    return w;
  }

  double real(std::string_view word, std::string_view field) {
    double v = 0.0;
    const auto r = std::from_chars(word.data(), word.data() + word.size(), v);
    if (r.ec != std::errc{} || r.ptr != word.data() + word.size()) fail(field, "not a number");
    if (!std::isfinite(v)) fail(field, "not finite");
    return v;
  }

  long integer(std::string_view word, std::string_view field) {
    long v = 0;
    const auto r = std::from_chars(word.data(), word.data() + word.size(), v);
    if (r.ec != std::errc{} || r.ptr != word.data() + word.size()) fail(field, "not an integer");
    return v;
  }

  bool at_end() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    return pos_ >= text_.size();
  }

  [[noreturn]] void fail(std::string_view field, const std::string& message) const {
    throw IoError(source_, line_number_, std::string(field), message);
  }

 private:
  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  std::size_t line_number_ = 0;
};

TreeNode parse_node(ModelParser& p, long expected_index) {
  const std::vector<std::string_view> w = p.line("node");
  if (w[0] != "node") p.fail("node", "expected 'node'");
  if (w.size() < 3 || p.integer(w[1], "node.index") != expected_index) {
    p.fail("node.index", "expected node " + std::to_string(expected_index));
  }
  TreeNode n;
  if (w[2] == "leaf") {
    if (w.size() != 5) p.fail("node", "a leaf has: node <i> leaf <positive> <negative>");
    n.positive_weight = p.real(w[3], "node.positive");
    n.negative_weight = p.real(w[4], "node.negative");
  } else if (w[2] == "split") {
    if (w.size() != 9) {
      p.fail("node", "a split has: node <i> split <feature> <threshold> <left> <right> "
                     "<positive> <negative>");
    }
    n.feature = static_cast<int>(p.integer(w[3], "node.feature"));
    if (n.feature < 0 || n.feature >= kSlipFeatureCount) p.fail("node.feature", "out of range");
    n.threshold = p.real(w[4], "node.threshold");
    n.left = static_cast<int>(p.integer(w[5], "node.left"));
    n.right = static_cast<int>(p.integer(w[6], "node.right"));
    n.positive_weight = p.real(w[7], "node.positive");
    n.negative_weight = p.real(w[8], "node.negative");
  } else {
    p.fail("node.type", "expected 'leaf' or 'split'");
  }
  return n;
}

DecisionTree parse_tree(ModelParser& p, int version) {
  const std::vector<std::string_view> f = p.line("features");
  if (f[0] != "features") p.fail("features", "expected 'features'");
  std::string names;
  for (std::size_t i = 1; i < f.size(); ++i) names += (i > 1 ? " " : "") + std::string(f[i]);
  const std::string_view expected = version == 1 ? kFeatureNames : kImuFeatureNames;
  if (names != expected) p.fail("features", "expected '" + std::string(expected) + "'");
  const long count = p.integer(p.keyed("nodes", 1)[1], "nodes");
  if (count < 1 || count > 1'000'000) p.fail("nodes", "must be between 1 and 1000000");
  const int features = version == 1 ? kWheelSlipFeatureCount : kSlipFeatureCount;
  std::vector<TreeNode> nodes;
  for (long i = 0; i < count; ++i) {
    nodes.push_back(parse_node(p, i));
    if (nodes.back().feature >= features) {
      p.fail("node.feature", "out of range (version " + std::to_string(version) + " has " +
                                 std::to_string(features) + " features)");
    }
  }
  try {
    return DecisionTree(std::move(nodes), kSlipFeatureCount);
  } catch (const std::invalid_argument& e) {
    p.fail("nodes", e.what());
  }
}

}  // namespace

bool SlipModel::uses_imu() const {
  if (kind != Kind::kTree) return false;
  return std::any_of(tree.nodes().begin(), tree.nodes().end(), [](const TreeNode& n) {
    return !n.is_leaf() && is_imu_slip_feature(n.feature);
  });
}

bool SlipModel::needs_version_2() const {
  if (kind != Kind::kTree) return false;
  return std::any_of(tree.nodes().begin(), tree.nodes().end(), [](const TreeNode& n) {
    return !n.is_leaf() && n.feature >= kWheelSlipFeatureCount;
  });
}

bool SlipModel::is_slip(const SlipFeatures& f) const {
  if (kind == Kind::kThreshold) return same_side_difference(f) > threshold_m_s;
  return tree.classify(f);
}

void SlipTrainingConfig::validate() const {
  tree.validate();
  if (!(window_s > 0.0) || !std::isfinite(window_s)) {
    throw ConfigError("SlipTrainingConfig.window_s must be positive");
  }
  if (!(validation_fraction > 0.0 && validation_fraction < 1.0)) {
    throw ConfigError("SlipTrainingConfig.validation_fraction must lie in (0, 1)");
  }
  for (const double w : positive_weights) {
    if (!(w > 0.0) || !std::isfinite(w)) {
      throw ConfigError("SlipTrainingConfig.positive_weights must be positive and finite");
    }
  }
}

Dataset slip_dataset(const Run& run, double window_s) {
  if (run.wheel_ticks.size() < 2) throw std::invalid_argument("slip_dataset: run has no wheel ticks");
  if (run.truth.empty()) throw std::invalid_argument("slip_dataset: run has no ground truth");
  const std::vector<SlipFeatures> features =
      slip_features(run.wheel_ticks, run.imu, run.info.robot_description, window_s);
  Dataset data{.feature_count = kSlipFeatureCount};
  std::size_t hint = 0;
  for (std::size_t i = 0; i < features.size(); ++i) {
    const double t = run.wheel_ticks[i + 1].t_s;
    if (t < run.truth.front().t_s || t > run.truth.back().t_s) continue;
    hint = nearest_truth(run.truth, t, hint);
    const TruthState& s = run.truth[hint];
    data.add(features[i], s.slipping || s.stuck);
  }
  return data;
}

SlipModel train_slip_tree(const std::vector<Dataset>& runs, const SlipTrainingConfig& config) {
  config.validate();
  if (runs.empty()) throw std::invalid_argument("train_slip_tree: no training runs");
  SlipModel model{.kind = SlipModel::Kind::kTree, .window_s = config.window_s};
  TreeConfig grow = config.tree;
  grow.ccp_alpha = 0.0;
  double alpha = config.tree.ccp_alpha;
  double chosen_weight = config.tree.positive_weight;
  bool long_window = true;  // without validation runs: every feature
  if (runs.size() >= 2) {
    // Choose the weight and pruning strength on held-out runs (not samples: samples of one
    // run are strongly correlated in time).
    const auto held = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::round(config.validation_fraction * static_cast<double>(runs.size()))));
    const Dataset fit = pool(runs, 0, runs.size() - held);
    const Dataset validation = pool(runs, runs.size() - held, runs.size());
    std::vector<double> weights = config.positive_weights;
    if (weights.empty()) weights.push_back(config.tree.positive_weight);
    if (fit.size() > 0 && validation.size() > 0) {
      double best_f1 = -1.0;
      // The long window's features too, or the short window's alone: more features fit the
      // training runs better but may choose worse splits on few runs; ties go to the short.
      for (const bool with_long : {false, true}) {
        const Dataset fit_set = with_long ? fit : short_window_only(fit);
        for (const double weight : weights) {
          grow.positive_weight = weight;
          const DecisionTree full = DecisionTree::train(fit_set, grow);
          for (double a : full.pruning_alphas()) {
            const double f1 = tree_f1(full.pruned(a), validation);
            // Ties within one weight go to the larger alpha (the smaller tree), across weights
            // to the first.
            if (f1 > best_f1 || (f1 == best_f1 && weight == chosen_weight && with_long == long_window)) {
              best_f1 = f1;
              alpha = a;
              chosen_weight = weight;
              long_window = with_long;
            }
          }
        }
      }
    }
  }
  grow.positive_weight = chosen_weight;
  grow.ccp_alpha = alpha;
  const Dataset all = pool(runs, 0, runs.size());
  model.tree = DecisionTree::train(long_window ? all : short_window_only(all), grow);
  return model;
}

SlipModel train_slip_threshold(const std::vector<Dataset>& runs, double window_s) {
  const Dataset all = pool(runs, 0, runs.size());
  if (all.size() == 0) throw std::invalid_argument("train_slip_threshold: no samples");
  // Sweep the threshold over the sorted feature values: F1 for "slip if value > threshold".
  std::vector<std::pair<double, bool>> values;
  std::size_t positives = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const SlipFeatures f{all.row(i)[0], all.row(i)[1], all.row(i)[2], all.row(i)[3]};
    values.emplace_back(same_side_difference(f), all.labels[i] != 0);
    positives += all.labels[i] != 0 ? 1 : 0;
  }
  std::sort(values.begin(), values.end());
  SlipModel model{.kind = SlipModel::Kind::kThreshold, .window_s = window_s,
                  .threshold_m_s = values.back().first};
  double best_f1 = -1.0;
  std::size_t tp = positives;  // predicted positive: every value above the threshold
  std::size_t fp = all.size() - positives;
  for (std::size_t k = 0; k < values.size(); ++k) {
    // Threshold between values[k] and values[k+1]: samples 0..k are predicted negative.
    (values[k].second ? tp : fp) -= 1;
    if (k + 1 < values.size() && !(values[k].first < values[k + 1].first)) continue;
    const double f1 = tp == 0 ? 0.0 : 2.0 * static_cast<double>(tp) /
                                          static_cast<double>(2 * tp + fp + (positives - tp));
    if (f1 > best_f1) {
      best_f1 = f1;
      model.threshold_m_s = k + 1 < values.size()
                                ? 0.5 * (values[k].first + values[k + 1].first)
                                : values[k].first;
    }
  }
  return model;
}

ClassificationStats evaluate_slip(const SlipModel& model, const Dataset& data) {
  ClassificationStats stats;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const std::span<const double> r = data.row(i);
    SlipFeatures f{};
    std::copy_n(r.begin(), std::min<std::size_t>(r.size(), f.size()), f.begin());
    stats.add(model.is_slip(f), data.labels[i] != 0);
  }
  return stats;
}

std::string slip_model_to_text(const SlipModel& model) {
  std::ostringstream out;
  // A model that looks at the short window's wheel features alone stays version 1 (readable
  // by older code).
  const bool v2 = model.needs_version_2();
  out << kMagic << (v2 ? " 2\n" : " 1\n");
  out << "kind " << (model.kind == SlipModel::Kind::kTree ? "tree" : "threshold") << '\n';
  out << "window_s " << format_double(model.window_s) << '\n';
  if (model.kind == SlipModel::Kind::kThreshold) {
    out << "threshold_m_s " << format_double(model.threshold_m_s) << '\n';
    return out.str();
  }
  out << "features " << (v2 ? kImuFeatureNames : kFeatureNames) << '\n';
  out << "nodes " << model.tree.nodes().size() << '\n';
  for (std::size_t i = 0; i < model.tree.nodes().size(); ++i) {
    const TreeNode& n = model.tree.nodes()[i];
    out << "node " << i;
    if (n.is_leaf()) {
      out << " leaf";
    } else {
      out << " split " << n.feature << ' ' << format_double(n.threshold) << ' ' << n.left << ' '
          << n.right;
    }
    out << ' ' << format_double(n.positive_weight) << ' ' << format_double(n.negative_weight)
        << '\n';
  }
  return out.str();
}

SlipModel slip_model_from_text(std::string_view text, const std::string& source) {
  ModelParser p(text, source);
  const std::vector<std::string_view> header = p.line("header");
  if (header.size() != 2 || header[0] != kMagic) {
    p.fail("header", "expected '" + std::string(kMagic) + " 1' or '" + std::string(kMagic) + " 2'");
  }
  if (header[1] != "1" && header[1] != "2") {
    p.fail("header.version", "unsupported version " + std::string(header[1]) + " (this build reads 1 and 2)");
  }
  const int version = header[1] == "1" ? 1 : 2;
  SlipModel model;
  const std::string_view kind = p.keyed("kind", 1)[1];
  if (kind != "tree" && kind != "threshold") p.fail("kind", "expected 'tree' or 'threshold'");
  model.kind = kind == "tree" ? SlipModel::Kind::kTree : SlipModel::Kind::kThreshold;
  model.window_s = p.real(p.keyed("window_s", 1)[1], "window_s");
  if (!(model.window_s > 0.0)) p.fail("window_s", "must be positive");
  if (model.kind == SlipModel::Kind::kThreshold) {
    model.threshold_m_s = p.real(p.keyed("threshold_m_s", 1)[1], "threshold_m_s");
  } else {
    model.tree = parse_tree(p, version);
  }
  if (!p.at_end()) {
    p.line("end");
    p.fail("end", "unexpected content after the model");
  }
  return model;
}

}  // namespace rfidslam::tracking
