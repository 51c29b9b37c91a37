#include "rfidslam/experiments/paper_experiments.hpp"

#include <map>
#include <memory>
#include <mutex>

#include "rfidslam/experiments/table.hpp"
#include "rfidslam/explore/fig3c.hpp"
#include "rfidslam/io/atomic_file.hpp"
#include "rfidslam/viz/plot.hpp"

namespace rfidslam::experiments {
namespace {
namespace fs = std::filesystem;

void write_common(const std::vector<RunResult>& results, const fs::path& out) {
  write_summary_csv(out / "summary.csv", summarize_by_cell(results));
  write_runs_csv(out / "runs.csv", results);
}

// One building per area, shared read-only by the runs (as in the paper: runs differ only in
// the robots' start positions).
const world::World& fig3c_world_cached(double area) {
  static std::mutex mutex;
  static std::map<double, std::unique_ptr<world::World>> cache;
  const std::lock_guard lock(mutex);
  auto& slot = cache[area];
  if (!slot) slot = std::make_unique<world::World>(explore::fig3c_world(area));
  return *slot;
}

std::map<std::string, double> fig3c_run(const RunSpec& spec) {
  return explore::run_fig3c(fig3c_world_cached(std::stod(spec.params.at("map"))),
                            std::stoi(spec.params.at("robots")),
                            explore::parse_coordination(spec.params.at("mode")), spec.seed);
}

// Per map: exploration score by team size, one bar per coordination mode, 95 % CI.
void fig3c_report(const std::vector<RunResult>& results, const fs::path& out) {
  write_common(results, out);
  const std::vector<SummaryRow> rows = summarize_by_cell(results);
  std::map<std::string, std::map<std::string, std::map<std::string, CellStat>>> by_map;
  for (const SummaryRow& row : rows) {
    by_map[row.params.at("map")][row.params.at("mode")][row.params.at("robots")] =
        row.stats.at("score");
  }
  for (const auto& [map, modes] : by_map) {
    viz::BarPlot plot{
        "Exploration score, " + map + " m^2", "explored area / distance [m]", {}, {}, {}};
    for (const auto& [robots, stat] : modes.begin()->second) plot.categories.push_back(robots);
    for (const auto& [mode, by_robots] : modes) {
      viz::BarSeries s{mode, {}, {}, {}};
      for (const std::string& robots : plot.categories) {
        const auto it = by_robots.find(robots);
        s.values.push_back(it == by_robots.end() ? 0.0 : it->second.mean);
        s.errors.push_back(it == by_robots.end() ? 0.0 : it->second.ci95);
      }
      plot.series.push_back(std::move(s));
    }
    viz::render_plot(plot, out / ("fig3c_" + map + ".png"));
  }
}

}  // namespace

Experiment kleiner_fig3c_experiment() {
  return {"kleiner-fig3c",
          "Kleiner Fig. 3c: exploration score, 1-5 robots, none/rfid/full/radio",
          100,
          [] {
            return cartesian_cells({{"map", {"263", "589", "1240"}},
                                    {"robots", {"1", "2", "3", "4", "5"}},
                                    {"mode", {"none", "rfid", "full", "radio"}}});
          },
          fig3c_run,
          fig3c_report};
}

}  // namespace rfidslam::experiments
