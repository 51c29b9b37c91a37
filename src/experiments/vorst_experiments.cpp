// Vorst & Zell (2010) Tables I-III as sweeps over run_vorst_tour (see vorst_experiments.hpp).
#include "rfidslam/experiments/vorst_experiments.hpp"

#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "rfidslam/core/random.hpp"
#include "rfidslam/experiments/datasets.hpp"
#include "rfidslam/experiments/table.hpp"
#include "rfidslam/experiments/vorst.hpp"
#include "rfidslam/graph/robust_kernel.hpp"
#include "rfidslam/io/atomic_file.hpp"
#include "rfidslam/io/map_io.hpp"
#include "rfidslam/world/from_map.hpp"
#include "rfidslam/world/placement.hpp"

namespace rfidslam::experiments {
namespace {
namespace fs = std::filesystem;

using TourValues = std::vector<std::map<std::string, double>>;

const std::vector<double> kThresholds{0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
const std::vector<std::string> kPowers{"0", "4", "8", "12"};
// vorst-wander: the tours' lateral wander, sigma [m].
const std::vector<std::string> kWanders{"0", "0.1", "0.2", "0.3", "0.4"};
constexpr std::size_t kTours = 13;       // Table I/II
constexpr std::size_t kPowerTours = 7;   // Table III
constexpr std::uint64_t kWorldSeed = 2010;

/// Dataset maps of about the paper's 195 m^2, and how their free region is read.
const std::map<std::string, world::FreeRegion> kMaps{
    {"aws_small_house", world::FreeRegion::kLargestComponent}};  // ROS map, 156 m^2

std::vector<std::string> tour_names(std::size_t count) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(std::to_string(i));
  return out;
}

/// A dataset map with UHF tags on its walls at the Vorst density (no slip, no debris, as the
/// generated Vorst world), built once per name and shared read-only by the runs.
std::shared_ptr<const world::World> map_world(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const world::World>> cache;
  const std::lock_guard lock(mutex);
  auto& slot = cache[name];
  if (!slot) {
    const auto region = kMaps.find(name);
    if (region == kMaps.end()) throw std::invalid_argument("vorst: unknown map " + name);
    world::FromMapOptions options;
    options.keep = region->second;
    world::World w = world::world_from_occupancy(io::read_map(dataset_map_yaml(name)).grid, options);
    w.name = name;
    Rng rng = make_rng(kWorldSeed, "vorst-" + name);
    w.uhf_tags = world::place_uhf_tags(w, world::UhfTagPlacement{}, rng);
    slot = std::make_shared<const world::World>(std::move(w));
  }
  return slot;
}

std::map<std::string, double> vorst_run(const RunSpec& spec) {
  VorstTourSpec tour;
  tour.tour = std::stoul(spec.params.at("tour"));
  // Paired: the simulation seed depends on the tour and repetition only, so every power level
  // (and map) of a tour drives the same odometry noise and the rows differ only by the reader.
  tour.seed = derive_seed(derive_seed(spec.master_seed, "vorst-tour"),
                          std::uint64_t{tour.tour * 1000 + spec.repetition});
  tour.world_seed = kWorldSeed;
  const auto power = spec.params.find("power_db");
  if (power != spec.params.end()) tour.power_reduction_db = std::stod(power->second);
  // Lateral wander of the tours (vorst-wander: sigma in metres; absent = off).
  const auto wander = spec.params.find("wander");
  if (wander != spec.params.end()) tour.wander.sigma_m = std::stod(wander->second);
  const auto map = spec.params.find("map");
  if (map != spec.params.end()) tour.world = map_world(map->second);
  // Optional robust kernel on the loop edges (vorst-maps: "none", the paper's, and "dcs").
  const auto robust = spec.params.find("robust");
  if (robust != spec.params.end()) {
    tour.pipeline.optimizer.robust = {graph::parse_robust_kernel(robust->second), 1.0, true};
  }
  // Sequence support before screening (beyond the paper; "support=0" turns it off).
  const auto support = spec.params.find("support");
  tour.pipeline.support_min = support == spec.params.end() ? 1 : std::stoul(support->second);
  tour.thresholds = kThresholds;
  std::map<std::string, double> v = run_vorst_tour(tour);
  if (tour.world) v["world_tags"] = double(tour.world->uhf_tags.size());
  return v;
}

/// Full-power runs only (Tables I and II).
TourValues full_power(const std::vector<RunResult>& results) {
  TourValues out;
  for (const RunResult& r : results) {
    const auto it = r.spec.params.find("power_db");
    if (it == r.spec.params.end() || std::stod(it->second) == 0.0) out.push_back(r.values);
  }
  return out;
}

/// Table III's grouping; at full power only the first kPowerTours tours, as in the paper.
std::map<double, TourValues> by_power(const std::vector<RunResult>& results) {
  std::map<double, TourValues> out;
  for (const RunResult& r : results) {
    if (std::stoul(r.spec.params.at("tour")) < kPowerTours) {
      out[std::stod(r.spec.params.at("power_db"))].push_back(r.values);
    }
  }
  return out;
}

void write_runs(const std::vector<RunResult>& results, const fs::path& out) {
  write_summary_csv(out / "summary.csv", summarize_by_cell(results));
  write_runs_csv(out / "runs.csv", results);
}

/// The runs per robust kernel: "" (none, the paper's) and e.g. "_dcs".
std::map<std::string, std::vector<RunResult>> by_kernel(const std::vector<RunResult>& results) {
  std::map<std::string, std::vector<RunResult>> out;
  for (const RunResult& r : results) {
    const auto robust = r.spec.params.find("robust");
    const bool plain = robust == r.spec.params.end() || robust->second == "none";
    out[plain ? "" : "_" + robust->second].push_back(r);
  }
  return out;
}

// Tables I and II come from the same cells (13 tours, full power, same seeds): each sweep
// writes both, without a kernel (table1.md, the paper's) and with DCS (table1_dcs.md).
void table1_report(const std::vector<RunResult>& results, const fs::path& out) {
  write_runs(results, out);
  for (const auto& [kernel, runs] : by_kernel(results)) {
    io::write_file_atomic(out / ("table1" + kernel + ".md"), vorst_table1(full_power(runs), kThresholds));
    io::write_file_atomic(out / ("table2" + kernel + ".md"), vorst_table2(full_power(runs), kThresholds));
  }
}

void table3_report(const std::vector<RunResult>& results, const fs::path& out) {
  write_runs(results, out);
  io::write_file_atomic(out / "table3.md", vorst_table3(by_power(results), 0.8));
}

// The wander sweep: per sigma, Table I (13 tours, full power) and Table III (tours 0-6, four
// powers) from the same cells, and the curve of both against sigma.
void wander_report(const std::vector<RunResult>& results, const fs::path& out) {
  write_runs(results, out);
  std::map<std::string, std::vector<RunResult>> per_sigma;
  for (const RunResult& r : results) per_sigma[r.spec.params.at("wander")].push_back(r);
  std::map<double, VorstWanderRuns> curve;
  for (const auto& [sigma, runs] : per_sigma) {
    VorstWanderRuns& c = curve[std::stod(sigma)];
    c.full_power = full_power(runs);
    c.by_power = by_power(runs);
    io::write_file_atomic(out / ("table1_wander" + sigma + ".md"),
                          vorst_table1(c.full_power, kThresholds));
    io::write_file_atomic(out / ("table3_wander" + sigma + ".md"), vorst_table3(c.by_power, 0.8));
  }
  io::write_file_atomic(out / "wander.md", vorst_wander_table(curve, 0.8));
}

void maps_report(const std::vector<RunResult>& results, const fs::path& out) {
  write_runs(results, out);
  // One set of tables per map and kernel: "aws_small_house" (no kernel) and "..._dcs".
  std::map<std::string, std::vector<RunResult>> per_map;
  for (const auto& [kernel, runs] : by_kernel(results)) {
    for (const RunResult& r : runs) per_map[r.spec.params.at("map") + kernel].push_back(r);
  }
  for (const auto& [map, runs] : per_map) {
    const TourValues full = full_power(runs);
    io::write_file_atomic(out / ("table1_" + map + ".md"), vorst_table1(full, kThresholds));
    io::write_file_atomic(out / ("table2_" + map + ".md"), vorst_table2(full, kThresholds));
    io::write_file_atomic(out / ("table3_" + map + ".md"), vorst_table3(by_power(runs), 0.8));
  }
}

/// 13 tours at full power and the first seven at each reduced power, per map (if any) and
/// robust kernel (if any given).
std::vector<Params> power_cells(const std::vector<std::string>& maps,
                                const std::vector<std::string>& kernels = {""}) {
  std::vector<Params> cells;
  for (const std::string& map : maps) {
    for (const std::string& kernel : kernels) {
      for (const std::string& power : kPowers) {
        for (std::size_t t = 0; t < (power == "0" ? kTours : kPowerTours); ++t) {
          Params p{{"power_db", power}, {"tour", std::to_string(t)}};
          if (!map.empty()) p["map"] = map;
          if (!kernel.empty()) p["robust"] = kernel;
          cells.push_back(p);
        }
      }
    }
  }
  return cells;
}

}  // namespace

/// Tables I and II: 13 tours at full power, no kernel (the paper's) and DCS on the loop edges
/// (with the pipeline's kernel-weight pruning).
std::vector<Params> table1_cells() {
  return cartesian_cells({{"robust", {"none", "dcs"}}, {"tour", tour_names(kTours)}});
}

Experiment vorst_table1_experiment() {
  return {"vorst-table1",
          "Vorst Table I: residual error per threshold, 13 tours, full power, no kernel and DCS",
          1,
          table1_cells,
          vorst_run,
          table1_report};
}

Experiment vorst_table2_experiment() {
  return {"vorst-table2",
          "Vorst Table II: error and number of inferred constraints, no kernel and DCS",
          1,
          table1_cells,
          vorst_run,
          table1_report};
}

Experiment vorst_table3_experiment() {
  return {"vorst-table3",
          "Vorst Table III: power full, -4, -8, -12 dB on seven tours",
          1,
          [] {
            return cartesian_cells(
                {{"power_db", kPowers}, {"tour", tour_names(kPowerTours)}});
          },
          vorst_run,
          table3_report};
}

Experiment vorst_wander_experiment() {
  return {"vorst-wander",
          "Vorst Tables I and III against the tours' lateral wander (sigma 0 to 0.4 m)",
          1,
          [] {
            std::vector<Params> cells;
            for (const std::string& sigma : kWanders) {
              for (Params p : power_cells({""})) {
                p["wander"] = sigma;
                cells.push_back(p);
              }
            }
            return cells;
          },
          vorst_run,
          wander_report};
}

Experiment vorst_maps_experiment() {
  return {"vorst-maps",
          "Vorst Tables I-III on a dataset map (aws_small_house, 156 m^2), no kernel and DCS",
          1,
          [] {
            std::vector<std::string> maps;
            for (const auto& [name, region] : kMaps) maps.push_back(name);
            return power_cells(maps, {"none", "dcs"});
          },
          vorst_run,
          maps_report};
}

}  // namespace rfidslam::experiments
