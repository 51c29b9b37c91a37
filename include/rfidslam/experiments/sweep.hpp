// Sweeps: an experiment's plan of runs (parameter cells x repetitions, one derived seed each),
// executed in parallel, resumably and in shards, with per-run results stored as JSON files so
// that shards run anywhere (e.g. a Slurm job array) and merge into the same tables.
//
// Output folder layout: manifest.json (experiment, master seed, runs per cell, plan size),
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

/// One run of a sweep: its place in the full plan, its cell and its seed.
struct RunSpec {
  std::size_t index = 0;
  Params params;
  std::size_t repetition = 0;
  std::uint64_t seed = 0;         ///< derive_seed(master_seed, index): one per run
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

/// The plan of a sweep: every cell repeated runs_per_cell times, seeds derived from the master
/// seed and the run's index in the full plan (so shards and job counts don't change results).
std::vector<RunSpec> make_plan(const std::vector<Params>& cells,
                               std::size_t runs_per_cell,
                               std::uint64_t master_seed);

/// The cartesian product of named value lists, e.g. {{"map", {"263", "589"}}, {"noise", ...}}.
std::vector<Params> cartesian_cells(
    const std::vector<std::pair<std::string, std::vector<std::string>>>& axes);

/// The cells whose value of every named parameter is one of the given values, e.g.
/// {{"map", {"1240"}}}: `rfidslam experiment NAME --only map=1240`. A subset is a sweep of its
/// own (its runs get the seeds of their place in the subset's plan). Throws
/// std::invalid_argument naming a parameter no cell has, or when no cell is left.
std::vector<Params> select_cells(const std::vector<Params>& cells,
                                 const std::map<std::string, std::vector<std::string>>& only);

using RunFunction = std::function<std::map<std::string, double>(const RunSpec&)>;

/// Runs this shard's part of the plan into out_dir, skipping runs already stored there
/// (resume). Returns every stored result of the plan found in out_dir afterwards, in plan
/// order. Throws std::runtime_error after the sweep if any run threw (its message, and how many).
std::vector<RunResult> run_sweep(const std::string& experiment,
                                 const std::vector<RunSpec>& plan,
                                 const RunFunction& run,
                                 const SweepOptions& options,
                                 const std::filesystem::path& out_dir);

/// Reads the stored results of several output folders of the same sweep into out_dir (which
/// may be one of them). Throws std::runtime_error if the manifests disagree or two folders hold
/// different results for one run. Returns all results in plan order.
std::vector<RunResult> merge_sweeps(const std::vector<std::filesystem::path>& dirs,
                                    const std::filesystem::path& out_dir);

/// The manifest of a sweep folder.
struct Manifest {
  std::string experiment;
  std::uint64_t master_seed = 0;
  std::size_t runs_per_cell = 0;
  std::size_t plan_size = 0;
};
Manifest read_manifest(const std::filesystem::path& dir);

/// Number of runs of the plan that have no stored result yet.
std::size_t missing_runs(const std::vector<RunResult>& results, std::size_t plan_size);

}  // namespace rfidslam::experiments
