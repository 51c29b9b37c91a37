// The named experiments of `rfidslam experiment NAME`: each reproduces a table or figure of
// one of the papers (or goes beyond them) as a sweep of runs and a report.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "rfidslam/experiments/sweep.hpp"

namespace rfidslam::experiments {

struct Experiment {
  std::string name;         ///< e.g. "kleiner-fig3ab"
  std::string description;  ///< one line: what it reproduces
  std::size_t default_runs = 100;
  /// The cells of the sweep.
  std::function<std::vector<Params>()> cells;
  /// One run: returns the measured values.
  RunFunction run;
  /// Writes tables and figures from all results into the output folder.
  std::function<void(const std::vector<RunResult>&, const std::filesystem::path&)> report;
  /// The cells run unless the user selects otherwise: for a sweep with variants beyond the
  /// paper, the paper's protocol (e.g. {{"tracker", {"odometry"}}}); empty: every cell.
  Selection default_only = {};
};

/// The cells a sweep runs: those of `only` (`--only`), and for every parameter `only` does not
/// name, the experiment's default_only, unless every_variant (`--all`). Throws
/// std::invalid_argument as select_cells does.
std::vector<Params> planned_cells(const Experiment& experiment, const Selection& only,
                                  bool every_variant);

/// Every experiment, in the order of registry.cpp's list (one factory per experiment file).
const std::vector<Experiment>& all_experiments();
/// The experiment of that name; throws std::invalid_argument listing the known names.
const Experiment& find_experiment(const std::string& name);

}  // namespace rfidslam::experiments
