// `rfidslam train-slip RUN... --out MODEL`: trains Kleiner's slip detector (a pruned CART tree
// over the four wheel-velocity differences) on labelled runs, and reports precision and recall
// on held-out runs next to the threshold baseline.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "rfidslam/io/atomic_file.hpp"
#include "rfidslam/io/run_io.hpp"
#include "rfidslam/tracking/slip_detector.hpp"

namespace rfidslam::app {
namespace {

struct TrainArgs {
  std::vector<std::string> runs;
  std::vector<std::string> test_runs;
  std::string out;
  double window_s = 0.2;
  int max_depth = 10;
  std::size_t min_samples_leaf = 20;
};

nlohmann::ordered_json stats(const tracking::ClassificationStats& s) {
  const auto num = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); };
  return {{"precision", num(s.precision())}, {"recall", num(s.recall())}, {"f1", num(s.f1())},
          {"accuracy", num(s.accuracy())},   {"true_positive", s.true_positive},
          {"false_positive", s.false_positive}, {"false_negative", s.false_negative},
          {"true_negative", s.true_negative}};
}

std::vector<tracking::Dataset> datasets(const std::vector<std::string>& paths, double window_s) {
  std::vector<tracking::Dataset> out;
  for (const std::string& p : paths) {
    try {
      out.push_back(tracking::slip_dataset(io::read_run(p), window_s));
    } catch (const std::invalid_argument& e) {
      throw UsageError("train-slip: " + p + ": " + e.what());
    }
  }
  return out;
}

void run_train(const TrainArgs& a) {
  const tracking::SlipTrainingConfig config{
      .tree = {.max_depth = a.max_depth, .min_samples_leaf = a.min_samples_leaf}, .window_s = a.window_s};
  config.validate();
  const std::vector<tracking::Dataset> train = datasets(a.runs, a.window_s);
  const tracking::SlipModel tree = tracking::train_slip_tree(train, config);
  const tracking::SlipModel threshold = tracking::train_slip_threshold(train, a.window_s);
  io::write_file_atomic(a.out, tracking::slip_model_to_text(tree));
  nlohmann::ordered_json report{{"command", "train-slip"},
                                {"model", a.out},
                                {"training_runs", a.runs.size()},
                                {"leaves", tree.tree.leaf_count()},
                                {"depth", tree.tree.depth()},
                                {"threshold_m_s", threshold.threshold_m_s}};
  if (!a.test_runs.empty()) {
    tracking::Dataset test{.feature_count = tracking::kSlipFeatureCount};
    for (const tracking::Dataset& d : datasets(a.test_runs, a.window_s)) test.append(d);
    report["held_out"] = {{"runs", a.test_runs.size()},
                          {"samples", test.size()},
                          {"tree", stats(tracking::evaluate_slip(tree, test))},
                          {"threshold", stats(tracking::evaluate_slip(threshold, test))}};
  }
  std::cout << report.dump() << '\n';
}

void add_train_slip_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("train-slip", "Train the slip detector on labelled runs");
  auto a = std::make_shared<TrainArgs>();
  cmd->add_option("runs", a->runs, "run folders with wheel ticks and ground truth")->required();
  cmd->add_option("--out", a->out, "model file to write")->required();
  cmd->add_option("--test", a->test_runs, "held-out run folders: precision and recall vs the threshold");
  cmd->add_option("--window", a->window_s, "feature window [s]");
  cmd->add_option("--max-depth", a->max_depth, "tree depth limit");
  cmd->add_option("--min-leaf", a->min_samples_leaf, "least samples per leaf");
  cmd->callback([a] { run_train(*a); });
}

RFIDSLAM_REGISTER_COMMAND("", add_train_slip_command);

}  // namespace
}  // namespace rfidslam::app
