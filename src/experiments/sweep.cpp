#include "rfidslam/experiments/sweep.hpp"


#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "files.hpp"
#include "rfidslam/core/random.hpp"

namespace rfidslam::experiments {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

fs::path run_file(const fs::path& dir, std::size_t index) {
  return dir / "runs" / (std::to_string(index) + ".json");
}

json to_json(const RunResult& r) {
  return {{"index", r.spec.index},
          {"repetition", r.spec.repetition},
          {"seed", r.spec.seed},
          {"params", r.spec.params},
          {"values", r.values}};
}

RunResult result_from_json(const json& j, const fs::path& file) {
  try {
    RunResult r;
    r.spec.index = j.at("index").get<std::size_t>();
    r.spec.repetition = j.at("repetition").get<std::size_t>();
    r.spec.seed = j.at("seed").get<std::uint64_t>();
    r.spec.params = j.at("params").get<Params>();
    for (const auto& [name, value] : j.at("values").items()) {
      r.values[name] =
          value.is_null() ? std::numeric_limits<double>::quiet_NaN() : value.get<double>();
    }
    return r;
  } catch (const json::exception& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
}

json read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
}

json manifest_json(const Manifest& m) {
  return {{"experiment", m.experiment},
          {"master_seed", m.master_seed},
          {"runs_per_cell", m.runs_per_cell},
          {"plan_size", m.plan_size()},
          {"cells", m.cells}};
}

Manifest manifest_from_json(const json& j, const fs::path& file) {
  if (!j.contains("cells")) {
    throw std::runtime_error(file.string() +
                             ": no 'cells': the folder was written before run seeds came from "
                             "their cell and repetition; run the sweep into a new folder");
  }
  try {
    return {j.at("experiment").get<std::string>(), j.at("master_seed").get<std::uint64_t>(),
            j.at("runs_per_cell").get<std::size_t>(), j.at("cells").get<std::vector<Params>>()};
  } catch (const json::exception& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
}

bool same_sweep(const Manifest& a, const Manifest& b) {
  return a.experiment == b.experiment && a.master_seed == b.master_seed &&
         a.runs_per_cell == b.runs_per_cell && a.cells == b.cells;
}

std::string describe(const Manifest& m) {
  return m.experiment + ", seed " + std::to_string(m.master_seed) + ", " +
         std::to_string(m.runs_per_cell) + " runs per cell, " + std::to_string(m.cells.size()) +
         " cells";
}

// Writes the manifest, or checks that the folder already holds the same sweep.
void claim_folder(const fs::path& dir, const Manifest& manifest) {
  const fs::path file = dir / "manifest.json";
  if (fs::exists(file)) {
    const Manifest existing = manifest_from_json(read_json(file), file);
    if (!same_sweep(existing, manifest)) {
      std::string hint = "use another --out";
      if (existing.runs_per_cell != manifest.runs_per_cell) {
        hint += ", or to change its run count 'rfidslam experiment merge " + dir.string() +
                " --out NEW --runs " + std::to_string(manifest.runs_per_cell) +
                "' and resume into NEW";
      }
      throw std::runtime_error(dir.string() + " holds another sweep (" + describe(existing) +
                               ") than this one (" + describe(manifest) + "): " + hint);
    }
    return;
  }
  write_file_creating_folders(file, manifest_json(manifest).dump(2) + "\n");
}

// The cells of a plan, in the order of their first run.
std::vector<Params> cells_of(const std::vector<RunSpec>& plan) {
  std::vector<Params> cells;
  for (const RunSpec& spec : plan) {
    if (std::find(cells.begin(), cells.end(), spec.params) == cells.end()) {
      cells.push_back(spec.params);
    }
  }
  return cells;
}

bool same_run(const RunSpec& a, const RunSpec& b) {
  return a.params == b.params && a.repetition == b.repetition && a.seed == b.seed;
}

std::optional<RunResult> stored_result(const fs::path& dir, std::size_t index) {
  const fs::path file = run_file(dir, index);
  if (!fs::exists(file)) return std::nullopt;
  return result_from_json(read_json(file), file);
}

// The plan's runs stored in dir, in plan order; a stored file that holds another run than the
// plan's at its index is an error (a folder edited by hand or by another tool).
std::vector<RunResult> stored_results(const fs::path& dir, const std::vector<RunSpec>& plan) {
  std::vector<RunResult> results;
  for (const RunSpec& spec : plan) {
    std::optional<RunResult> r = stored_result(dir, spec.index);
    if (!r) continue;
    if (!same_run(r->spec, spec)) {
      throw std::runtime_error(run_file(dir, spec.index).string() +
                               ": holds another run than the plan's (cell, repetition or seed)");
    }
    results.push_back(std::move(*r));
  }
  return results;
}

}  // namespace

std::vector<Params> cartesian_cells(
    const std::vector<std::pair<std::string, std::vector<std::string>>>& axes) {
  std::vector<Params> cells{Params{}};
  for (const auto& [name, values] : axes) {
    std::vector<Params> next;
    for (const Params& cell : cells) {
      for (const std::string& value : values) {
        Params p = cell;
        p[name] = value;
        next.push_back(std::move(p));
      }
    }
    cells = std::move(next);
  }
  return cells;
}

std::vector<Params> select_cells(const std::vector<Params>& cells, const Selection& only) {
  for (const auto& [name, values] : only) {
    const bool known = std::any_of(cells.begin(), cells.end(),
                                   [&](const Params& c) { return c.contains(name); });
    if (!known) throw std::invalid_argument("no cell has a parameter '" + name + "'");
  }
  std::vector<Params> selected;
  for (const Params& cell : cells) {
    const bool keep = std::all_of(only.begin(), only.end(), [&](const auto& filter) {
      const auto it = cell.find(filter.first);
      return it != cell.end() && std::find(filter.second.begin(), filter.second.end(),
                                           it->second) != filter.second.end();
    });
    if (keep) selected.push_back(cell);
  }
  if (selected.empty()) throw std::invalid_argument("no cell matches the selection");
  return selected;
}

std::string cell_key(const Params& cell) {
  std::string key;
  for (const auto& [name, value] : cell) {
    if (!key.empty()) key += ';';
    key += name + '=' + value;
  }
  return key;
}

std::uint64_t run_seed(std::uint64_t master_seed, const Params& cell, std::size_t repetition) {
  return derive_seed(derive_seed(master_seed, cell_key(cell)), std::uint64_t{repetition});
}

std::vector<RunSpec> make_plan(const std::vector<Params>& cells,
                               std::size_t runs_per_cell,
                               std::uint64_t master_seed) {
  std::vector<RunSpec> plan;
  plan.reserve(cells.size() * runs_per_cell);
  for (const Params& cell : cells) {
    for (std::size_t rep = 0; rep < runs_per_cell; ++rep) {
      plan.push_back({plan.size(), cell, rep, run_seed(master_seed, cell, rep), master_seed});
    }
  }
  return plan;
}

std::vector<RunResult> run_sweep(const std::string& experiment,
                                 const std::vector<RunSpec>& plan,
                                 const RunFunction& run,
                                 const SweepOptions& options,
                                 const fs::path& out_dir) {
  if (options.shard.count == 0 || options.shard.index >= options.shard.count) {
    throw std::invalid_argument("shard must be K/N with 0 <= K < N");
  }
  if (options.jobs == 0) throw std::invalid_argument("jobs must be at least 1");
  claim_folder(out_dir, {experiment, options.master_seed, options.runs_per_cell, cells_of(plan)});

  std::vector<const RunSpec*> todo;
  for (const RunSpec& spec : plan) {
    if (spec.index % options.shard.count != options.shard.index) continue;
    if (!fs::exists(run_file(out_dir, spec.index))) todo.push_back(&spec);
  }

  std::mutex mutex;
  std::atomic<std::size_t> done{0};
  std::size_t failures = 0;
  std::string first_failure;
  const auto report = [&](std::size_t finished) {
    if (!options.progress) return;
    const std::lock_guard lock(mutex);
    options.progress(finished, todo.size(), experiment);
  };
  report(0);
  tbb::task_arena arena(static_cast<int>(options.jobs));
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, todo.size(), [&](std::size_t i) {
      const RunSpec& spec = *todo[i];
      try {
        const RunResult result{spec, run(spec)};
        write_file_creating_folders(run_file(out_dir, spec.index), to_json(result).dump() + "\n");
      } catch (const std::exception& e) {
        const std::lock_guard lock(mutex);
        if (failures++ == 0) {
          first_failure = "run " + std::to_string(spec.index) + ": " + e.what();
        }
      }
      report(++done);
    });
  });
  if (failures > 0) {
    throw std::runtime_error(std::to_string(failures) + " of " + std::to_string(todo.size()) +
                             " runs failed; first: " + first_failure);
  }
  return stored_results(out_dir, plan);
}

Manifest read_manifest(const fs::path& dir) {
  const fs::path file = dir / "manifest.json";
  if (!fs::exists(file)) throw std::runtime_error(dir.string() + " has no manifest.json");
  return manifest_from_json(read_json(file), file);
}

namespace {

// The manifest of the merged sweep: the union of the folders' cells, with runs_per_cell runs
// each (0: the most any folder has).
Manifest merged_manifest(const std::vector<fs::path>& dirs, const std::vector<Manifest>& manifests,
                         std::size_t runs_per_cell) {
  Manifest merged = manifests.front();
  merged.cells.clear();
  merged.runs_per_cell = runs_per_cell;
  for (std::size_t d = 0; d < dirs.size(); ++d) {
    const Manifest& m = manifests[d];
    if (m.experiment != merged.experiment || m.master_seed != merged.master_seed) {
      throw std::runtime_error(dirs[d].string() + " holds another sweep (" + describe(m) +
                               ") than " + dirs.front().string() + " (" +
                               describe(manifests.front()) +
                               "): merge joins shards, cell selections and run counts of one "
                               "experiment and master seed");
    }
    if (runs_per_cell == 0) merged.runs_per_cell = std::max(merged.runs_per_cell, m.runs_per_cell);
    for (const Params& cell : m.cells) {
      if (std::find(merged.cells.begin(), merged.cells.end(), cell) == merged.cells.end()) {
        merged.cells.push_back(cell);
      }
    }
  }
  return merged;
}

// The run of spec stored in the folder with this manifest, if the folder planned and ran it.
std::optional<RunResult> stored_run_of(const fs::path& dir, const Manifest& manifest,
                                       const RunSpec& spec) {
  const auto& cells = manifest.cells;
  const auto cell = std::find(cells.begin(), cells.end(), spec.params);
  if (cell == cells.end() || spec.repetition >= manifest.runs_per_cell) return std::nullopt;
  const auto index =
      static_cast<std::size_t>(cell - cells.begin()) * manifest.runs_per_cell + spec.repetition;
  std::optional<RunResult> r = stored_result(dir, index);
  if (!r) return std::nullopt;
  if (!same_run(r->spec, spec)) {
    throw std::runtime_error(run_file(dir, index).string() +
                             ": holds another run than its manifest's plan");
  }
  return r;
}

}  // namespace

std::vector<RunResult> merge_sweeps(const std::vector<fs::path>& dirs, const fs::path& out_dir,
                                    std::size_t runs_per_cell) {
  if (dirs.empty()) throw std::invalid_argument("merge needs at least one folder");
  std::vector<Manifest> manifests;
  for (const fs::path& dir : dirs) manifests.push_back(read_manifest(dir));
  const Manifest merged = merged_manifest(dirs, manifests, runs_per_cell);
  const std::vector<RunSpec> plan = make_plan(merged.cells, merged.runs_per_cell,
                                              merged.master_seed);
  claim_folder(out_dir, merged);
  for (const RunSpec& spec : plan) {
    std::optional<RunResult> found;
    for (std::size_t d = 0; d < dirs.size(); ++d) {
      std::optional<RunResult> r = stored_run_of(dirs[d], manifests[d], spec);
      if (!r) continue;
      r->spec.index = spec.index;
      if (found && to_json(*found) != to_json(*r)) {
        throw std::runtime_error("run " + cell_key(spec.params) + " repetition " +
                                 std::to_string(spec.repetition) + " differs between folders");
      }
      found = std::move(r);
    }
    if (found && !fs::exists(run_file(out_dir, spec.index))) {
      write_file_creating_folders(run_file(out_dir, spec.index), to_json(*found).dump() + "\n");
    }
  }
  return stored_results(out_dir, plan);
}

std::size_t missing_runs(const std::vector<RunResult>& results, std::size_t plan_size) {
  return plan_size - results.size();
}

}  // namespace rfidslam::experiments
