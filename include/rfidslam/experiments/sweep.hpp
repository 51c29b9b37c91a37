// Sweeps: an experiment's plan of runs (parameter cells x repetitions, one derived seed each),
// executed in parallel, resumably and in shards, with per-run results stored as JSON files so
// that shards run anywhere (e.g. a Slurm job array) and merge into the same tables.
//
// Output folder layout: manifest.json (experiment, master seed, runs per cell, cells),
// runs/<index>.json (one finished run), and whatever the experiment's report writes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "rfidslam/core/progress.hpp"

namespace rfidslam::experiments {

/// Parameters of one cell of a sweep, e.g. {"map": "589", "noise": "3"}; ordered by name.
using Params = std::map<std::string, std::string>;

/// Allowed values per parameter, e.g. {{"map", {"589", "1240"}}} (`--only map=589,1240`).
using Selection = std::map<std::string, std::vector<std::string>>;

/// One run of a sweep: its place in the full plan, its cell and its seed.
struct RunSpec {
  std::size_t index = 0;
  Params params;
  std::size_t repetition = 0;
  std::uint64_t seed = 0;         ///< run_seed(master_seed, params, repetition)
  std::uint64_t master_seed = 0;  ///< the sweep's, for runs that pair seeds across cells
};

/// What one run measured: named numbers (errors, times, counts).
struct RunResult {
  RunSpec spec;
  std::map<std::string, double> values;
};

/// Which part of the plan this process runs: the runs whose index % count == index.
struct Shard {
  std::size_t index = 0;
  std::size_t count = 1;
};

struct SweepOptions {
  std::size_t runs_per_cell = 100;
  std::uint64_t master_seed = 1;
  std::size_t jobs = 1;  ///< parallel runs (threads)
  Shard shard;
  ProgressFn progress;  ///< called from worker threads, serialised
};

/// A cell's parameters as one text, "map=589;noise=bad" (names in order).
std::string cell_key(const Params& cell);

/// A run's seed: from the master seed, its cell's parameters and its repetition only. So shards,
/// job counts, `--only` and `--runs` never change a run: `--runs 20` is the first 20
/// repetitions of `--runs 100`, and a selection's runs are the full sweep's runs of its cells.
std::uint64_t run_seed(std::uint64_t master_seed, const Params& cell, std::size_t repetition);

/// The plan of a sweep: every cell repeated runs_per_cell times, indexed in order (cell by cell),
/// each run seeded by run_seed.
std::vector<RunSpec> make_plan(const std::vector<Params>& cells,
                               std::size_t runs_per_cell,
                               std::uint64_t master_seed);

/// The cartesian product of named value lists, e.g. {{"map", {"263", "589"}}, {"noise", ...}}.
std::vector<Params> cartesian_cells(
    const std::vector<std::pair<std::string, std::vector<std::string>>>& axes);

/// The cells whose value of every named parameter is one of the given values, e.g.
/// {{"map", {"1240"}}}: `rfidslam experiment NAME --only map=1240`. A subset is a sweep of its
/// own whose runs are those of the full sweep (same seeds, see run_seed). Throws
/// std::invalid_argument naming a parameter no cell has, or when no cell is left.
std::vector<Params> select_cells(const std::vector<Params>& cells, const Selection& only);

using RunFunction = std::function<std::map<std::string, double>(const RunSpec&)>;

/// Runs this shard's part of the plan into out_dir, skipping runs already stored there
/// (resume). Returns every stored result of the plan found in out_dir afterwards, in plan
/// order. Throws std::runtime_error after the sweep if any run threw (its message, and how many).
std::vector<RunResult> run_sweep(const std::string& experiment,
                                 const std::vector<RunSpec>& plan,
                                 const RunFunction& run,
                                 const SweepOptions& options,
                                 const std::filesystem::path& out_dir);

/// Joins the stored results of several output folders into out_dir: shards of one sweep (out_dir
/// may then be one of them), sweeps of different cell selections (`--only`), or sweeps with
/// different runs per cell, of the same experiment and master seed. The union of their cells
/// becomes out_dir's plan (in order of first appearance), with runs_per_cell runs per cell, or the
/// largest count among the folders when runs_per_cell is 0. A run's seed depends only on its cell
/// and repetition (run_seed), so a folder of 100 runs holds the first 100 of 400: merging it with
/// runs_per_cell = 400 and resuming the experiment into out_dir with `--runs 400` extends it.
/// Throws std::runtime_error if the folders belong to different sweeps, or two folders hold
/// different results for one run. Returns the stored results of the joined plan in plan order.
std::vector<RunResult> merge_sweeps(const std::vector<std::filesystem::path>& dirs,
                                    const std::filesystem::path& out_dir,
                                    std::size_t runs_per_cell = 0);

/// The manifest of a sweep folder: what was planned (the runs follow from it, see make_plan).
struct Manifest {
  std::string experiment;
  std::uint64_t master_seed = 0;
  std::size_t runs_per_cell = 0;
  std::vector<Params> cells;  ///< the selected cells, in plan order

  std::size_t plan_size() const { return cells.size() * runs_per_cell; }
};
Manifest read_manifest(const std::filesystem::path& dir);

/// Number of runs of the plan that have no stored result yet.
std::size_t missing_runs(const std::vector<RunResult>& results, std::size_t plan_size);

}  // namespace rfidslam::experiments
