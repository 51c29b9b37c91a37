// Simulator benchmarks: real-time factor of a 300 m tour with every sensor, cost growth with
// world size and UHF tag count, laser rays per second. With --write-uhf-plot=DIR it instead
// writes the measured-vs-simulated UHF detection curves (CSV + SVG) for docs/simulation.md; with
// --vorst-odometry=SETS it prints the vorst preset's odometry residual after alignment for every
// tour of SETS sets of the 13 Vorst tours (--noise=scale,track,wheel,turn overrides the preset's
// encoder noise, for calibration); with --vorst-tags[=field=value,...] the distinct UHF tags per
// inquiry over the 13 Vorst tours at four power levels (optionally with UHF model overrides);
// with --uhf-fit the default model's RMS against the measured table and a refit of its lobes.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "rfidslam/sim/odometry_error.hpp"
#include "rfidslam/sim/scenario.hpp"
#include "rfidslam/sim/sensors.hpp"
#include "rfidslam/sim/simulation.hpp"
#include "rfidslam/sim/uhf_calibration.hpp"
#include "rfidslam/world/generator.hpp"

namespace {

using namespace rfidslam;

const world::World& generated(double area_m2, bool shelves) {
  static std::map<std::pair<double, bool>, world::World> cache;
  auto it = cache.find({area_m2, shelves});
  if (it == cache.end()) {
    world::FloorPlanConfig c = sim::vorst_floor_plan(7);
    c.free_area_m2 = area_m2;
    c.shelves = shelves;
    it = cache.emplace(std::make_pair(area_m2, shelves), world::generate_floor_plan(c)).first;
  }
  return it->second;
}

// Simulated seconds per wall-clock second = the real-time factor.
void report(benchmark::State& state, double simulated_s) {
  state.counters["realtime_x"] =
      benchmark::Counter(simulated_s, benchmark::Counter::kIsIterationInvariantRate);
}

// Simulates the default robot on a random tour of length_m; returns the simulated seconds.
double run_tour(benchmark::State& state, const world::World& w, double length_m) {
  const sim::TourPlanner planner(w, sim::PlannerConfig{});
  Rng rng(3);
  sim::TourConfig tour_config;
  tour_config.length_m = length_m;
  const sim::Tour tour = planner.random_tour(tour_config, rng);
  const sim::RobotConfig robot = sim::robot_preset("default");
  double simulated = 0.0;
  for (auto _ : state) {
    const Run run = sim::simulate_robot(w, robot, tour.start, tour.waypoints, {});
    simulated = run.truth.back().t_s;
    benchmark::DoNotOptimize(run.scans.size());
  }
  report(state, simulated);
  return simulated;
}

void BM_Tour300m(benchmark::State& state) {
  const double simulated = run_tour(state, generated(195.0, true), 300.0);
  state.counters["simulated_s"] = simulated;
}
BENCHMARK(BM_Tour300m)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_WorldSize(benchmark::State& state) {
  const world::World& w = generated(static_cast<double>(state.range(0)), false);
  // Per-run setup (clearance transform of the whole grid, tag index, fading seeds): a run
  // with an empty path, timed once outside the loop (CPU).
  const sim::TourPlanner planner(w, sim::PlannerConfig{});
  Rng rng(3);
  const Pose2 at(planner.random_point(rng), 0.0);
  const std::clock_t start = std::clock();
  const Run idle = sim::simulate_robot(w, sim::robot_preset("default"), at, {}, {});
  benchmark::DoNotOptimize(idle.truth.size());
  state.counters["setup_cpu_ms"] =
      1000.0 * static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
  state.counters["simulated_s"] = run_tour(state, w, 300.0);
  state.counters["uhf_tags"] = static_cast<double>(w.uhf_tags.size());
}
BENCHMARK(BM_WorldSize)
    ->Arg(200)
    ->Arg(2000)
    ->Arg(20000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

// An open hall of `tags` / 2 m^2 with tags at random on a lattice of walls-free floor.
world::World hall_with_tags(std::int64_t tags) {
  const double side = std::sqrt(static_cast<double>(tags) / 2.0) + 2.0;
  const int cells = static_cast<int>(side / 0.1);
  world::World w;
  w.name = "hall";
  w.materials =
      GridMap<world::Material>(MapLimits(0.1, Vec2::Zero(), cells, cells), world::Material::kFree);
  w.slip = GridMap<std::uint8_t>(w.materials.limits(), 0);
  Rng rng(9);
  std::uniform_real_distribution<double> u(0.0, side);
  std::uniform_real_distribution<double> a(-kPi, kPi);
  for (std::int64_t i = 0; i < tags; ++i) {
    w.uhf_tags.push_back({TagId{static_cast<std::uint64_t>(i + 1)}, Vec2(u(rng), u(rng)), a(rng)});
  }
  return w;
}

void BM_UhfInquiry(benchmark::State& state) {
  const world::World w = hall_with_tags(state.range(0));
  sim::UhfReader reader(sim::UhfReaderConfig{}, w, 1);
  const double side = w.materials.limits().width_m();
  Rng rng(2);
  std::uniform_real_distribution<double> u(0.3 * side, 0.7 * side);
  for (auto _ : state) {
    benchmark::DoNotOptimize(reader.inquire(w, Pose2(u(rng), u(rng), 0.0), 0.0, rng));
  }
  state.counters["tags"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_UhfInquiry)->RangeMultiplier(10)->Range(100, 100000)->Unit(benchmark::kMicrosecond);

void BM_LaserScan(benchmark::State& state) {
  const world::World& w = generated(195.0, true);
  const sim::TourPlanner planner(w, sim::PlannerConfig{});
  Rng rng(4);
  const sim::LaserConfig laser;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        sim::simulate_scan(w, Pose2(planner.random_point(rng), 0.3), laser, 0, rng));
  }
  state.counters["rays"] = benchmark::Counter(static_cast<double>(laser.beams),
                                              benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_LaserScan)->Unit(benchmark::kMicrosecond);

// --- UHF plot: measured (LAAS) vs simulated detection by distance, four bearing bins. ---

sim::DetectionTable read_table(const std::string& path) {
  std::ifstream in(path);
  sim::DetectionTable t;
  in >> t.rows >> t.cols >> t.distance_bin_m >> t.bearing_bin_rad;
  t.p.resize(static_cast<std::size_t>(t.rows * t.cols));
  for (double& v : t.p) in >> v;
  t.check();
  return t;
}

// RMS of the default model against the measured table, and a refit of its lobes from the
// defaults (sim::fit_uhf_model): prints the fitted lobe parameters.
void uhf_fit() {
  const sim::DetectionTable measured =
      read_table(std::string(RFIDSLAM_SHARED_DIR) + "/datasets/rfid/laas_uhf_detection_polar.in");
  const sim::UhfFit fit = sim::fit_uhf_model(measured, sim::UhfModelConfig{});
  const sim::UhfModelConfig& m = fit.model;
  std::printf("defaults: RMS %.4f; refit: RMS %.4f after %d evaluations\n", fit.rms_start, fit.rms,
              fit.evaluations);
  std::printf(
      "main_range_m %.3f cardioid_a %.3f p_max %.3f tail_range_m %.3f tail_p %.3f "
      "tail_cos_exponent %.3f back_range_m %.3f back_p %.3f edge_db %.3f\n",
      m.main_range_m, m.cardioid_a, m.p_max, m.tail_range_m, m.tail_p, m.tail_cos_exponent,
      m.back_range_m, m.back_p, m.edge_db);
}

void write_uhf_plot(const std::string& dir) {
  const sim::DetectionTable measured =
      read_table(std::string(RFIDSLAM_SHARED_DIR) + "/datasets/rfid/laas_uhf_detection_polar.in");
  const sim::DetectionTable model = sim::model_table(sim::UhfModelConfig{}, measured);
  std::ofstream csv(dir + "/uhf_detection_fit.csv");
  csv << "distance_m,bearing_deg,measured_p,simulated_p\n";
  for (int r = 0; r < measured.rows; ++r) {
    for (int c = 0; c < measured.cols; ++c) {
      csv << (r + 0.5) * 0.2 << ',' << c * 10 + 5 << ',' << measured.at(r, c) << ','
          << model.at(r, c) << '\n';
    }
  }
  const int columns[] = {0, 4, 8, 17};
  const char* colours[] = {"#1f77b4", "#2ca02c", "#d62728", "#9467bd"};
  std::ofstream svg(dir + "/uhf_detection_fit.svg");
  const double W = 640, H = 360, L = 50, B = 40, T = 20, R = 150;
  auto px = [&](double d) { return L + d / 8.4 * (W - L - R); };
  auto py = [&](double p) { return H - B - p * (H - B - T); };
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
      << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' "
         "fill='white'/>\n";
  svg << "<line x1='" << L << "' y1='" << py(0) << "' x2='" << px(8.4) << "' y2='" << py(0)
      << "' stroke='black'/><line x1='" << L << "' y1='" << py(0) << "' x2='" << L << "' y2='"
      << py(1) << "' stroke='black'/>\n";
  for (int d = 0; d <= 8; d += 2) {
    svg << "<text x='" << px(d) - 4 << "' y='" << H - B + 16 << "'>" << d << "</text>\n";
  }
  for (int p = 0; p <= 4; ++p) {
    svg << "<text x='" << L - 30 << "' y='" << py(p / 4.0) + 4 << "'>" << p / 4.0 << "</text>\n";
  }
  svg << "<text x='" << px(3.5) << "' y='" << H - 6 << "'>distance [m]</text>\n";
  svg << "<text x='8' y='14'>detection probability per inquiry (dots: measured LAAS; lines: "
         "model)</text>\n";
  for (int k = 0; k < 4; ++k) {
    const int c = columns[k];
    svg << "<polyline fill='none' stroke='" << colours[k] << "' stroke-width='2' points='";
    for (int r = 0; r < model.rows; ++r)
      svg << px((r + 0.5) * 0.2) << ',' << py(model.at(r, c)) << ' ';
    svg << "'/>\n";
    for (int r = 0; r < measured.rows; ++r) {
      svg << "<circle cx='" << px((r + 0.5) * 0.2) << "' cy='" << py(measured.at(r, c))
          << "' r='2.5' fill='" << colours[k] << "'/>\n";
    }
    svg << "<text x='" << W - R + 10 << "' y='" << T + 20 + 18 * k << "' fill='" << colours[k]
        << "'>" << c * 10 << "-" << c * 10 + 10 << " deg</text>\n";
  }
  svg << "<text x='" << W - R + 10 << "' y='" << T + 110
      << "'>RMS over all bins: " << sim::rms_difference(model, measured) << "</text>\n</svg>\n";
  std::printf("wrote %s/uhf_detection_fit.{csv,svg}, RMS %.4f\n", dir.c_str(),
              sim::rms_difference(model, measured));
}

// --- Vorst preset calibration: odometry residual after rigid alignment per tour. ---

std::vector<double> parse_numbers(const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) v.push_back(std::stod(item));
  return v;
}

void vorst_odometry(int sets, const std::vector<double>& noise) {
  sim::RobotConfig robot = sim::robot_preset("vorst");
  robot.laser.enabled = false;
  robot.uhf.enabled = false;
  sim::OdometryNoise& n = robot.encoders.noise;
  double* fields[] = {&n.scale_sigma, &n.track_sigma, &n.wheel_sigma_m, &n.turn_sigma_rad};
  for (std::size_t i = 0; i < noise.size() && i < 4; ++i) *fields[i] = noise[i];
  std::printf("noise scale %g track %g wheel %g turn %g\n", n.scale_sigma, n.track_sigma,
              n.wheel_sigma_m, n.turn_sigma_rad);
  const world::World w = world::generate_floor_plan(sim::vorst_floor_plan(2010));
  std::printf("set,tour,length_m,residual_m,stuck_s,slip_s\n");
  std::vector<double> all;
  for (int set = 0; set < sets; ++set) {
    const std::vector<sim::Tour> tours =
        sim::vorst_tours(w, 100 + static_cast<std::uint64_t>(set));
    for (std::size_t i = 0; i < tours.size(); ++i) {
      sim::SimulationConfig config;
      config.seed = static_cast<std::uint64_t>(set) * tours.size() + i;
      const Run run = sim::simulate_robot(w, robot, tours[i].start, tours[i].waypoints, config);
      const double e = sim::aligned_mean_error(sim::truth_poses(run), run.odometry);
      all.push_back(e);
      int stuck = 0;
      int slipping = 0;
      for (const TruthState& t : run.truth) {
        stuck += t.stuck ? 1 : 0;
        slipping += t.slipping ? 1 : 0;
      }
      const double dt = 1.0 / robot.encoders.rate_hz;
      std::printf("%d,%zu,%.1f,%.3f,%.2f,%.2f\n", set, i, tours[i].length_m, e, stuck * dt,
                  slipping * dt);
    }
  }
  double mean = 0.0;
  for (const double e : all) mean += e / static_cast<double>(all.size());
  double var = 0.0;
  for (const double e : all) var += (e - mean) * (e - mean) / static_cast<double>(all.size() - 1);
  std::printf("mean %.3f std %.3f over %zu tours (paper 1.27 +- 0.65)\n", mean, std::sqrt(var),
              all.size());
}

// Distinct tags per inquiry (all antennas) of the vorst preset over the 13 Vorst tours (tour
// seed 100, run seed = tour index), at full power and 4, 8, 12 dB less. `overrides` sets UHF
// model fields ("field=value,..."; the numeric fields below), for calibration.
void vorst_tags(const std::string& overrides) {
  const world::World w = world::generate_floor_plan(sim::vorst_floor_plan(2010));
  const std::vector<sim::Tour> tours = sim::vorst_tours(w, 100);
  sim::RobotConfig base = sim::robot_preset("vorst");
  const std::map<std::string, double sim::UhfModelConfig::*> fields = {
      {"main_range_m", &sim::UhfModelConfig::main_range_m},
      {"cardioid_a", &sim::UhfModelConfig::cardioid_a},
      {"p_max", &sim::UhfModelConfig::p_max},
      {"tail_range_m", &sim::UhfModelConfig::tail_range_m},
      {"tail_p", &sim::UhfModelConfig::tail_p},
      {"tail_cos_exponent", &sim::UhfModelConfig::tail_cos_exponent},
      {"back_range_m", &sim::UhfModelConfig::back_range_m},
      {"back_p", &sim::UhfModelConfig::back_p},
      {"edge_db", &sim::UhfModelConfig::edge_db},
      {"shadowing_sigma_db", &sim::UhfModelConfig::shadowing_sigma_db},
      {"shadowing_correlation_m", &sim::UhfModelConfig::shadowing_correlation_m},
      {"fading_sigma_db", &sim::UhfModelConfig::fading_sigma_db},
      {"mounting_loss_db", &sim::UhfModelConfig::mounting_loss_db},
      {"mounting_sigma_db", &sim::UhfModelConfig::mounting_sigma_db},
      {"wall_loss_db", &sim::UhfModelConfig::wall_loss_db},
      {"facing_loss_db", &sim::UhfModelConfig::facing_loss_db},
      {"reflection_p", &sim::UhfModelConfig::reflection_p},
      {"reflection_range_m", &sim::UhfModelConfig::reflection_range_m}};
  std::stringstream list(overrides);
  for (std::string item; std::getline(list, item, ',');) {
    const std::size_t eq = item.find('=');
    const auto it = fields.find(item.substr(0, eq));
    if (eq == std::string::npos || it == fields.end()) {
      std::fprintf(stderr, "unknown override '%s'\n", item.c_str());
      std::exit(2);
    }
    base.uhf.model.*(it->second) = std::atof(item.c_str() + eq + 1);
  }
  base.laser.enabled = false;
  for (const double less_db : {0.0, 4.0, 8.0, 12.0}) {
    sim::RobotConfig robot = base;
    robot.uhf.power_dbm -= less_db;
    std::vector<std::size_t> counts;
    for (std::size_t i = 0; i < tours.size(); ++i) {
      sim::SimulationConfig config;
      config.seed = i;
      const Run run = sim::simulate_robot(w, robot, tours[i].start, tours[i].waypoints, config);
      for (const UhfInquiry& q : run.uhf_inquiries) {
        std::vector<std::uint64_t> ids;
        for (const UhfAntennaReads& a : q.antennas) {
          for (const UhfTagCount& t : a.tags) ids.push_back(t.tag.value);
        }
        std::sort(ids.begin(), ids.end());
        counts.push_back(
            static_cast<std::size_t>(std::unique(ids.begin(), ids.end()) - ids.begin()));
      }
    }
    std::sort(counts.begin(), counts.end());
    double sum = 0.0;
    for (const std::size_t n : counts) sum += static_cast<double>(n);
    const auto quantile = [&](double q) {
      return counts[static_cast<std::size_t>(q * static_cast<double>(counts.size() - 1))];
    };
    std::printf(
        "%.0f dBm: %.2f tags per inquiry (median %zu, p99 %zu, max %zu) over %zu inquiries\n",
        robot.uhf.power_dbm, sum / static_cast<double>(counts.size()), quantile(0.5),
        quantile(0.99), counts.back(), counts.size());
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> noise;
  int sets = 0;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--write-uhf-plot=", 17) == 0) {
      write_uhf_plot(argv[i] + 17);
      return 0;
    }
    if (std::strncmp(argv[i], "--noise=", 8) == 0) noise = parse_numbers(argv[i] + 8);
    if (std::strncmp(argv[i], "--vorst-odometry=", 17) == 0) sets = std::atoi(argv[i] + 17);
    if (std::strcmp(argv[i], "--uhf-fit") == 0) {
      uhf_fit();
      return 0;
    }
    if (std::strcmp(argv[i], "--vorst-tags") == 0) {
      vorst_tags("");
      return 0;
    }
    if (std::strncmp(argv[i], "--vorst-tags=", 13) == 0) {
      vorst_tags(argv[i] + 13);
      return 0;
    }
  }
  if (sets > 0) {
    vorst_odometry(sets, noise);
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
