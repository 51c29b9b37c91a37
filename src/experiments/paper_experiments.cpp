#include "rfidslam/experiments/paper_experiments.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <tuple>

#include "build_once.hpp"
#include "rfidslam/core/random.hpp"
#include "rfidslam/experiments/datasets.hpp"
#include "rfidslam/experiments/table.hpp"
#include "rfidslam/explore/fig3c.hpp"
#include "rfidslam/io/atomic_file.hpp"
#include "rfidslam/io/map_io.hpp"
#include "rfidslam/viz/plot.hpp"
#include "rfidslam/world/from_map.hpp"

namespace rfidslam::experiments {
namespace {
namespace fs = std::filesystem;

void write_common(const std::vector<RunResult>& results, const fs::path& out) {
  write_summary_csv(out / "summary.csv", summarize_by_cell(results));
  write_runs_csv(out / "runs.csv", results);
}

// Kleiner's three building sizes (generated, one fixed building per area) and the dataset
// maps of similar size (../shared/datasets/maps, HouseExpo and Willow Garage).
const std::vector<std::string> kFig3cMaps{"263", "589", "1240", "houseexpo_15ded3a1",
                                          "houseexpo_1eb932a2", "navtut_willow-full"};
const std::vector<std::string> kFig3cModes{"none", "rfid", "full", "radio"};

// One world per map, shared read-only by the runs (as in the paper: runs differ only in the
// robots' start positions).
const world::World& fig3c_world_cached(const std::string& map) {
  return build_once(map, [&] {
    const bool generated = !map.empty() && std::isdigit(static_cast<unsigned char>(map[0]));
    if (generated) return explore::fig3c_world(std::stod(map));
    world::World w = world::world_from_occupancy(io::read_map(dataset_map_yaml(map)).grid,
                                                 world::FromMapOptions{});
    w.name = map;
    return w;
  });
}

// The site of a map (start cells, explorable mask), made once: it is the same for every run
// and mode (the footprint and map grid of fig3c_config(), which the utility settings keep).
const explore::ExplorationSite& fig3c_site_cached(const std::string& map) {
  const world::World& w = fig3c_world_cached(map);
  return build_once(map, [&] { return explore::make_exploration_site(w, explore::fig3c_config()); });
}

// One run = the same start positions explored in every mode (paired: the modes' differences
// are not buried under the spread of start positions). Values "<mode>.<name>", and per run
// the ratios rfid/full and rfid/none of the score and the difference rfid - none.
std::map<std::string, double> fig3c_run(const RunSpec& spec) {
  const world::World& w = fig3c_world_cached(spec.params.at("map"));
  const int robots = std::stoi(spec.params.at("robots"));
  std::map<std::string, double> out;
  for (const std::string& mode : kFig3cModes) {
    std::map<std::string, double> values =
        explore::run_fig3c(w, fig3c_site_cached(spec.params.at("map")), robots,
                           explore::parse_coordination(mode), spec.seed);
    // Nobody moved (every start in a room whose door the inflated footprint cannot pass, seen on
    // HouseExpo maps): the score explored / distance is undefined, so it is left out.
    if (values.at("distance_m") <= 0.0) values.erase("score");
    for (const auto& [name, value] : values) out[mode + "." + name] = value;
  }
  auto ratio = [&](const std::string& a, const std::string& b, const std::string& name) {
    if (out.contains(a) && out.contains(b) && out.at(b) > 0.0) out[name] = out.at(a) / out.at(b);
  };
  ratio("rfid.score", "full.score", "rfid_over_full");
  ratio("rfid.score", "none.score", "rfid_over_none");
  if (out.contains("rfid.score") && out.contains("none.score")) {
    out["rfid_minus_none"] = out.at("rfid.score") - out.at("none.score");
  }
  return out;
}

std::string plus_minus(const SummaryRow& row, const std::string& value) {
  const auto it = row.stats.find(value);
  if (it == row.stats.end()) return "-";
  char text[64];
  std::snprintf(text, sizeof text, "%.3f ± %.3f (%zu)", it->second.mean, it->second.ci95,
                it->second.count);
  return text;
}

// Per cell, the paired (rfid, full) scores of the runs where both scored.
std::map<Params, std::vector<std::pair<double, double>>> rfid_full_pairs(
    const std::vector<RunResult>& results) {
  std::map<Params, std::vector<std::pair<double, double>>> out;
  for (const RunResult& r : results) {
    const auto rfid = r.values.find("rfid.score");
    const auto full = r.values.find("full.score");
    if (rfid != r.values.end() && full != r.values.end()) {
      out[r.spec.params].emplace_back(rfid->second, full->second);
    }
  }
  return out;
}

// mean rfid / mean full of a cell's pairs, "R ± h (n)".
std::string ratio_of_means_text(const std::vector<std::pair<double, double>>& pairs) {
  const CellStat s = ratio_of_means(pairs);
  if (s.count == 0 || !std::isfinite(s.mean)) return "-";
  char text[64];
  std::snprintf(text, sizeof text, "%.3f ± %.3f (%zu)", s.mean, s.ci95, s.count);
  return text;
}

// Per map: exploration score by team size, one bar per coordination mode, 95 % CI; table.md
// with every cell and the paired ratios: the mean of the per-run ratios rfid / full and the
// ratio of the mean scores (the plainer reading of "rfid reaches x % of full"; the mean of
// ratios is 5-9 points higher on the weak cells, docs/exploration.md session 8).
void fig3c_report(const std::vector<RunResult>& results, const fs::path& out) {
  write_common(results, out);
  const std::vector<SummaryRow> rows = summarize_by_cell(results);
  std::map<std::string, std::vector<const SummaryRow*>> by_map;
  for (const SummaryRow& row : rows) by_map[row.params.at("map")].push_back(&row);
  const auto pairs = rfid_full_pairs(results);
  std::string table =
      "| map | robots | none | rfid | full | radio | rfid / full (paired) "
      "| mean rfid / mean full (paired) | rfid / none (paired) "
      "| rfid - none (paired) |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const std::string& map : kFig3cMaps) {
    const auto it = by_map.find(map);
    if (it == by_map.end()) continue;
    std::vector<const SummaryRow*> cells = it->second;
    std::sort(cells.begin(), cells.end(), [](const SummaryRow* a, const SummaryRow* b) {
      return std::stoi(a->params.at("robots")) < std::stoi(b->params.at("robots"));
    });
    viz::BarPlot plot{"Exploration score, map " + map, "explored area / distance [m]", {}, {}, {},
                      "robots"};
    for (const SummaryRow* row : cells) plot.categories.push_back(row->params.at("robots"));
    for (const std::string& mode : kFig3cModes) {
      viz::BarSeries s{mode, {}, {}, {}};
      for (const SummaryRow* row : cells) {
        const auto stat = row->stats.find(mode + ".score");
        s.values.push_back(stat == row->stats.end() ? 0.0 : stat->second.mean);
        s.errors.push_back(stat == row->stats.end() ? 0.0 : stat->second.ci95);
      }
      plot.series.push_back(std::move(s));
    }
    viz::render_plot(plot, out / ("fig3c_" + map + ".png"));
    for (const SummaryRow* row : cells) {
      table += "| " + map + " | " + row->params.at("robots") + " |";
      for (const std::string& mode : kFig3cModes) {
        table += " " + plus_minus(*row, mode + ".score") + " |";
      }
      table += " " + plus_minus(*row, "rfid_over_full") + " | " +
               ratio_of_means_text(pairs.contains(row->params) ? pairs.at(row->params)
                                                                : decltype(pairs)::mapped_type{}) +
               " | " +
               plus_minus(*row, "rfid_over_none") + " | " + plus_minus(*row, "rfid_minus_none") +
               " |\n";
    }
  }
  io::write_file_atomic(out / "table.md", table);
}

// kleiner-fig3c-utility: the utility's form and the tag spacing, swept on the same starts.
// A setting is "none", "full", or "rfid" with modifiers separated by '_': g<gamma>, r<visit
// radius [m]>, s<tag spacing [m]>, m<magazine reserve> (ExploreConfig::magazine_reserve; the
// default here is fig3c_config()'s 0, a fixed spacing until the magazine is empty), sat
// (saturating penalty), open (UtilityVariant::kOpenIgnoresPast), unseen (kUnseenOnly), los
// (kLineOfSight), once (kCountPlaceOnce), own (kSkipOwnPlaces), at most one of these,
// k<k(f) radius [m]> (k0: no k(f)), d<tag drop stop [s]>, n<narrow-passage spacing [m]> (after
// s: s2_n1 drops every 2 m, every 1 m in narrow passages), c<coarse window side [cells]> (c0:
// version 1 tags without a coarse map), w<coarse cell [m]>, x<explored penalty>, u<coarse max
// unknown share>, oracle (ExploreConfig::coarse_oracle, a diagnostic bound); "rfid" alone is the
// default.
const std::vector<std::string> kUtilitySettings{
    "none",        "full",          "rfid",       "rfid_g0.3", "rfid_g3", "rfid_r2.5",
    "rfid_g3_r2.5", "rfid_s4",      "rfid_s1",    "rfid_sat",  "rfid_g3_sat", "rfid_m0.5",
    "rfid_m1",     "rfid_open",     "rfid_unseen", "rfid_los", "rfid_once", "rfid_own",
    "rfid_k0",     "rfid_d0",       "rfid_s1.5",  "rfid_s2_n1", "rfid_c0", "rfid_c16_w1.5",
    "rfid_x0",     "rfid_x2",       "rfid_c20",   "rfid_c13_w3", "rfid_c10_w4", "rfid_u0.5",
    "rfid_u1",     "rfid_oracle"};
// The cells where session 3 could not tell rfid from none, and two where it could; the two
// teams of two on the large maps, where the magazine runs out, and two cells session 4 left
// undecided (session 5); the default sweep's three undecided cells and the largest team on
// 1240 m^2 (session 6); the two cells of the nine where goal A was not shown (session 9) that
// were not here yet (session 10); the other eight team cells, so that a setting can be measured
// in all 24 (session 11).
const std::vector<std::pair<std::string, std::string>> kUtilityCells{
    {"263", "3"},  {"263", "5"},  {"houseexpo_15ded3a1", "5"}, {"houseexpo_1eb932a2", "3"},
    {"589", "2"},  {"1240", "3"}, {"navtut_willow-full", "3"}, {"1240", "2"},
    {"navtut_willow-full", "2"}, {"589", "5"}, {"houseexpo_1eb932a2", "4"},
    {"263", "4"},  {"houseexpo_1eb932a2", "5"}, {"1240", "5"}, {"263", "2"},
    {"houseexpo_15ded3a1", "4"}, {"589", "3"}, {"589", "4"}, {"1240", "4"},
    {"houseexpo_15ded3a1", "2"}, {"houseexpo_15ded3a1", "3"}, {"houseexpo_1eb932a2", "2"},
    {"navtut_willow-full", "4"}, {"navtut_willow-full", "5"}};

const std::map<std::string, explore::UtilityVariant> kVariantTokens{
    {"sat", explore::UtilityVariant::kSaturate},
    {"open", explore::UtilityVariant::kOpenIgnoresPast},
    {"unseen", explore::UtilityVariant::kUnseenOnly},
    {"los", explore::UtilityVariant::kLineOfSight},
    {"once", explore::UtilityVariant::kCountPlaceOnce},
    {"own", explore::UtilityVariant::kSkipOwnPlaces}};

explore::ExploreConfig utility_setting(const std::string& setting) {
  explore::ExploreConfig c = explore::fig3c_config();
  std::size_t begin = 0;
  bool first = true;
  while (begin <= setting.size()) {
    const std::size_t end = std::min(setting.find('_', begin), setting.size());
    const std::string token = setting.substr(begin, end - begin);
    begin = end + 1;
    if (first) {
      c.coordination = explore::parse_coordination(token);
      first = false;
    } else if (const auto variant = kVariantTokens.find(token); variant != kVariantTokens.end()) {
      if (c.utility.variant != explore::UtilityVariant::kDefault) {
        throw std::invalid_argument("kleiner-fig3c-utility: two utility variants in " + setting);
      }
      c.utility.variant = variant->second;
    } else if (token.size() > 1 && token[0] == 'c') {
      c.memory.coarse_cells = std::stoi(token.substr(1));
    } else if (token.size() > 1 && token[0] == 'w') {
      c.memory.coarse_cell_m = std::stod(token.substr(1));
    } else if (token == "oracle") {
      c.coarse_oracle = true;
    } else if (token.size() > 1 && token[0] == 'u') {
      c.memory.coarse_max_unknown = std::stod(token.substr(1));
    } else if (token.size() > 1 && token[0] == 'x') {
      c.utility.explored_penalty = std::stod(token.substr(1));
    } else if (token.size() > 1 && token[0] == 'k') {
      c.utility.k_radius_m = std::stod(token.substr(1));
    } else if (token.size() > 1 && token[0] == 'd') {
      c.tag_drop_s = std::stod(token.substr(1));
    } else if (token.size() > 1 && token[0] == 'g') {
      c.utility.gamma = std::stod(token.substr(1));
    } else if (token.size() > 1 && token[0] == 'r') {
      c.utility.visit_radius_m = std::stod(token.substr(1));
    } else if (token.size() > 1 && token[0] == 'm') {
      c.magazine_reserve = std::stod(token.substr(1));
    } else if (token.size() > 1 && token[0] == 'n') {
      c.drop_narrow_spacing_m = std::stod(token.substr(1));
    } else if (token.size() > 1 && token[0] == 's') {
      c.drop_spacing_m = std::stod(token.substr(1));
      c.drop_narrow_spacing_m = c.drop_spacing_m;
    } else {
      throw std::invalid_argument("kleiner-fig3c-utility: unknown setting " + setting);
    }
  }
  return c;
}

// Every setting of a repetition explores the same starts (seed from the repetition only).
std::map<std::string, double> utility_run(const RunSpec& spec) {
  const world::World& w = fig3c_world_cached(spec.params.at("map"));
  const std::uint64_t seed = derive_seed(spec.master_seed, "fig3c-utility." +
                                                               std::to_string(spec.repetition));
  const explore::ExploreConfig config = utility_setting(spec.params.at("setting"));
  std::map<std::string, double> values =
      explore::run_fig3c(w, fig3c_site_cached(spec.params.at("map")),
                         std::stoi(spec.params.at("robots")), config.coordination, seed, config);
  if (values.at("distance_m") <= 0.0) values.erase("score");
  return values;
}

// table.md: per cell and setting the mean score, overlap and distance, and the paired
// differences to "rfid" (the default) and to "none" on the same starts (mean, 95 % CI).
void utility_report(const std::vector<RunResult>& results, const fs::path& out) {
  write_common(results, out);
  using Key = std::tuple<std::string, std::string, std::size_t>;  // map, robots, repetition
  std::map<std::string, std::map<Key, double>> score;               // by setting
  for (const RunResult& r : results) {
    const auto it = r.values.find("score");
    if (it == r.values.end()) continue;
    score[r.spec.params.at("setting")][{r.spec.params.at("map"), r.spec.params.at("robots"),
                                        r.spec.repetition}] = it->second;
  }
  auto paired = [&](const std::string& a, const std::string& b, const std::string& map,
                    const std::string& robots) {
    std::vector<double> d;
    for (const auto& [key, value] : score[a]) {
      if (std::get<0>(key) != map || std::get<1>(key) != robots) continue;
      const auto other = score[b].find(key);
      if (other != score[b].end()) d.push_back(value - other->second);
    }
    if (d.size() < 2) return std::string("-");
    double mean = 0.0;
    for (const double x : d) mean += x;
    mean /= static_cast<double>(d.size());
    double var = 0.0;
    for (const double x : d) var += (x - mean) * (x - mean);
    var /= static_cast<double>(d.size() - 1);
    char text[64];
    std::snprintf(text, sizeof text, "%+.3f ± %.3f", mean,
                  1.96 * std::sqrt(var / static_cast<double>(d.size())));
    return std::string(text);
  };
  std::string table =
      "| map | robots | setting | score | overlap | distance [m] | - rfid (paired) | - none "
      "(paired) |\n|---|---|---|---|---|---|---|---|\n";
  const std::vector<SummaryRow> rows = summarize_by_cell(results);
  for (const auto& [map, robots] : kUtilityCells) {
    for (const std::string& setting : kUtilitySettings) {
      for (const SummaryRow& row : rows) {
        if (row.params.at("map") != map || row.params.at("robots") != robots ||
            row.params.at("setting") != setting) {
          continue;
        }
        table += "| " + map + " | " + robots + " | " + setting + " | " +
                 plus_minus(row, "score") + " | " + plus_minus(row, "overlap") + " | " +
                 plus_minus(row, "distance_m") + " | " + paired(setting, "rfid", map, robots) +
                 " | " + paired(setting, "none", map, robots) + " |\n";
      }
    }
  }
  io::write_file_atomic(out / "table.md", table);
}

}  // namespace

Experiment kleiner_fig3c_utility_experiment() {
  return {"kleiner-fig3c-utility",
          "Kleiner Fig. 3c: the utility's form (gamma, visit radius, saturation) and the tag "
          "spacing on the same starts, against none and full",
          20,
          [] {
            std::vector<Params> cells;
            for (const auto& [map, robots] : kUtilityCells) {
              for (const std::string& setting : kUtilitySettings) {
                cells.push_back({{"map", map}, {"robots", robots}, {"setting", setting}});
              }
            }
            return cells;
          },
          utility_run,
          utility_report};
}

Experiment kleiner_fig3c_experiment() {
  return {"kleiner-fig3c",
          "Kleiner Fig. 3c: exploration score, 1-5 robots, none/rfid/full/radio on the same starts",
          100,
          [] {
            return cartesian_cells(
                {{"map", kFig3cMaps}, {"robots", {"1", "2", "3", "4", "5"}}});
          },
          fig3c_run,
          fig3c_report};
}

}  // namespace rfidslam::experiments
