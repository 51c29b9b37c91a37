#include "rfidslam/experiments/registry.hpp"

#include <stdexcept>

#include "rfidslam/experiments/kleiner.hpp"
#include "rfidslam/experiments/paper_experiments.hpp"
#include "rfidslam/experiments/tracking_experiments.hpp"
#include "rfidslam/experiments/vorst_experiments.hpp"

namespace rfidslam::experiments {

const std::vector<Experiment>& all_experiments() {
  static const std::vector<Experiment> experiments = [] {
    return std::vector<Experiment>{kleiner_fig3ab_experiment(), kleiner_fig3ab_maps_experiment(),
                                   kleiner_timing_experiment(), kleiner_team_experiment(),
                                   kleiner_fig3c_experiment(),  kleiner_fig3c_utility_experiment(),
                                   vorst_table1_experiment(),   vorst_table2_experiment(),
                                   vorst_table3_experiment(),   vorst_maps_experiment(),
                                   vorst_wander_experiment(),   tracking_drift_experiment()};
  }();
  return experiments;
}

const Experiment& find_experiment(const std::string& name) {
  std::string known;
  for (const Experiment& e : all_experiments()) {
    if (e.name == name) return e;
    known += (known.empty() ? "" : ", ") + e.name;
  }
  throw std::invalid_argument("unknown experiment '" + name +
                              "'; known: " + (known.empty() ? "none" : known));
}

std::vector<Params> planned_cells(const Experiment& experiment, const Selection& only,
                                  bool every_variant) {
  Selection selection = only;
  if (!every_variant) {
    for (const auto& [name, values] : experiment.default_only) selection.try_emplace(name, values);
  }
  if (selection.empty()) return experiment.cells();
  return select_cells(experiment.cells(), selection);
}

}  // namespace rfidslam::experiments
