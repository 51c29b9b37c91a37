#include "rfidslam/experiments/paper_experiments.hpp"

#include <map>
#include <memory>
#include <mutex>

#include "rfidslam/experiments/table.hpp"
#include "rfidslam/explore/fig3c.hpp"
#include "rfidslam/fingerprints/experiment.hpp"
#include "rfidslam/io/atomic_file.hpp"
#include "rfidslam/viz/plot.hpp"

namespace rfidslam::experiments {
namespace {
namespace fs = std::filesystem;

const std::vector<double> kThresholds{0.5, 0.6, 0.7, 0.8, 0.9, 1.0};

std::vector<std::string> tour_names(std::size_t count) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(std::to_string(i));
  return out;
}

std::map<std::string, double> vorst_run(const RunSpec& spec) {
  fingerprints::VorstTourSpec tour;
  tour.tour = std::stoul(spec.params.at("tour"));
  tour.seed = spec.seed;
  const auto power = spec.params.find("power_db");
  if (power != spec.params.end()) tour.power_reduction_db = std::stod(power->second);
  tour.thresholds = kThresholds;
  return fingerprints::run_vorst_tour(tour);
}

std::vector<std::map<std::string, double>> values_of(const std::vector<RunResult>& results) {
  std::vector<std::map<std::string, double>> out;
  for (const RunResult& r : results) out.push_back(r.values);
  return out;
}

void write_common(const std::vector<RunResult>& results, const fs::path& out) {
  write_summary_csv(out / "summary.csv", summarize_by_cell(results));
  write_runs_csv(out / "runs.csv", results);
}

void table1_report(const std::vector<RunResult>& results, const fs::path& out) {
  write_common(results, out);
  io::write_file_atomic(out / "table1.md",
                        fingerprints::vorst_table1(values_of(results), kThresholds));
}

void table2_report(const std::vector<RunResult>& results, const fs::path& out) {
  write_common(results, out);
  io::write_file_atomic(out / "table2.md",
                        fingerprints::vorst_table2(values_of(results), kThresholds));
}

void table3_report(const std::vector<RunResult>& results, const fs::path& out) {
  write_common(results, out);
  std::map<double, std::vector<std::map<std::string, double>>> by_power;
  for (const RunResult& r : results) {
    by_power[std::stod(r.spec.params.at("power_db"))].push_back(r.values);
  }
  io::write_file_atomic(out / "table3.md", fingerprints::vorst_table3(by_power, 0.8));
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

Experiment vorst_table1_experiment() {
  return {"vorst-table1",
          "Vorst Table I: residual error per threshold, 13 tours, full power",
          1,
          [] {
            return cartesian_cells({{"tour", tour_names(13)}});
          },
          vorst_run,
          table1_report};
}

Experiment vorst_table2_experiment() {
  return {"vorst-table2",
          "Vorst Table II: error and number of inferred constraints",
          1,
          [] {
            return cartesian_cells({{"tour", tour_names(13)}});
          },
          vorst_run,
          table2_report};
}

Experiment vorst_table3_experiment() {
  return {"vorst-table3",
          "Vorst Table III: power full, -4, -8, -12 dB on seven tours",
          1,
          [] {
            return cartesian_cells({{"power_db", {"0", "4", "8", "12"}}, {"tour", tour_names(7)}});
          },
          vorst_run,
          table3_report};
}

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
