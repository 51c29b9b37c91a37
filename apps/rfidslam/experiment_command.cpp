// `rfidslam experiment NAME --out DIR [--runs N] [--jobs J] [--shard K/N] [--seed S]`,
// `rfidslam experiment merge DIR... --out DIR` and `rfidslam experiment list`.
#include <charconv>
#include <map>
#include <string_view>
#include <iostream>
#include <thread>

#include "command.hpp"
#include "rfidslam/experiments/registry.hpp"
#include "terminal.hpp"

namespace rfidslam::app {
namespace {

namespace ex = rfidslam::experiments;

ex::Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  ex::Shard shard;
  const auto parse = [&](std::string_view s, std::size_t& out) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && end == s.data() + s.size() && !s.empty();
  };
  if (slash == std::string::npos || !parse(std::string_view(text).substr(0, slash), shard.index) ||
      !parse(std::string_view(text).substr(slash + 1), shard.count) || shard.count == 0 ||
      shard.index >= shard.count) {
    throw UsageError("--shard: expected K/N with 0 <= K < N, got '" + text + "'");
  }
  return shard;
}

struct RunArgs {
  std::string name;
  std::string out;
  std::size_t runs = 0;
  std::size_t jobs = 0;
  std::string shard = "0/1";
  std::uint64_t seed = 1;
  std::vector<std::string> only;  ///< "key=v1,v2" filters on the cells
  bool all = false;               ///< every variant, not only the experiment's default cells
};

// "map=589,1240" -> {"map", {"589", "1240"}}.
ex::Selection parse_only(const std::vector<std::string>& args) {
  ex::Selection only;
  for (const std::string& arg : args) {
    const auto eq = arg.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size()) {
      throw UsageError("--only: expected KEY=VALUE[,VALUE...], got '" + arg + "'");
    }
    std::vector<std::string>& values = only[arg.substr(0, eq)];
    std::string_view rest = std::string_view(arg).substr(eq + 1);
    while (!rest.empty()) {
      const auto comma = rest.find(',');
      values.emplace_back(rest.substr(0, comma));
      rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    }
  }
  return only;
}

std::vector<ex::Params> planned_cells(const ex::Experiment& experiment, const RunArgs& args) {
  try {
    return ex::planned_cells(experiment, parse_only(args.only), args.all);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--only: ") + e.what());
  }
}

// "tracker=odometry drops=preset": the cells an experiment runs by default.
std::string describe(const ex::Selection& selection) {
  std::string text;
  for (const auto& [name, values] : selection) {
    text += (text.empty() ? "" : " ") + name + "=";
    for (std::size_t i = 0; i < values.size(); ++i) text += (i ? "," : "") + values[i];
  }
  return text;
}

void run_experiment(const RunArgs& args) {
  const ex::Experiment& experiment = ex::find_experiment(args.name);
  ex::SweepOptions options;
  options.runs_per_cell = args.runs > 0 ? args.runs : experiment.default_runs;
  options.master_seed = args.seed;
  options.jobs = args.jobs > 0 ? args.jobs : std::max(1u, std::thread::hardware_concurrency());
  options.shard = parse_shard(args.shard);
  options.progress = terminal_progress();
  const auto plan =
      ex::make_plan(planned_cells(experiment, args), options.runs_per_cell, args.seed);
  const auto results = ex::run_sweep(experiment.name, plan, experiment.run, options, args.out);
  const std::size_t missing = ex::missing_runs(results, plan.size());
  if (missing > 0) {
    std::cout << "{\"experiment\": \"" << experiment.name << "\", \"runs_done\": " << results.size()
              << ", \"runs_missing\": " << missing
              << ", \"note\": \"other shards pending; run 'rfidslam experiment merge'\"}\n";
    return;
  }
  experiment.report(results, args.out);
  std::cout << "{\"experiment\": \"" << experiment.name << "\", \"runs_done\": " << results.size()
            << ", \"out\": \"" << args.out << "\"}\n";
}

// Joins sweep folders into out; with runs > 0 the joined sweep has that many runs per cell, and
// runs no folder holds are left for `rfidslam experiment NAME --out OUT --runs N` to add.
void merge(const std::vector<std::string>& dirs, const std::string& out, std::size_t runs) {
  std::vector<std::filesystem::path> paths(dirs.begin(), dirs.end());
  const ex::Experiment& experiment = ex::find_experiment(ex::read_manifest(paths.front()).experiment);
  const auto results = ex::merge_sweeps(paths, out, runs);
  const ex::Manifest manifest = ex::read_manifest(out);
  const std::size_t missing = ex::missing_runs(results, manifest.plan_size());
  if (missing > 0 && runs == 0) {
    throw std::runtime_error("merged folders still miss " + std::to_string(missing) + " of " +
                             std::to_string(manifest.plan_size()) + " runs");
  }
  if (missing > 0) {
    std::cout << "{\"experiment\": \"" << experiment.name << "\", \"runs_done\": " << results.size()
              << ", \"runs_missing\": " << missing << ", \"note\": \"resume with 'rfidslam experiment "
              << experiment.name << " --out " << out << " --runs " << manifest.runs_per_cell
              << "' and the same --only\"}\n";
    return;
  }
  experiment.report(results, out);
  std::cout << "{\"experiment\": \"" << experiment.name << "\", \"runs_done\": " << results.size()
            << ", \"out\": \"" << out << "\"}\n";
}

void add_experiment_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "experiment", "Run a named reproduction of a paper's table or figure as a sweep");
  auto args = std::make_shared<RunArgs>();
  cmd->add_option("name", args->name, "experiment name (see 'rfidslam experiment list')");
  cmd->add_option("--out", args->out, "output folder (resumes if it holds this sweep)");
  cmd->add_option("--runs", args->runs, "runs per cell (default: the experiment's)");
  cmd->add_option("--jobs", args->jobs, "parallel runs (default: all cores)");
  cmd->add_option("--shard", args->shard, "run only shard K of N (K/N), e.g. a job array index");
  cmd->add_option("--seed", args->seed, "master seed");
  cmd->add_option("--only", args->only,
                  "run only the cells with these values, KEY=V1[,V2...] (repeatable)");
  cmd->add_flag("--all", args->all,
                "every variant: ignore the experiment's default cells (the paper's protocol)");

  CLI::App* list = cmd->add_subcommand("list", "List the experiments");
  list->callback([] {
    for (const ex::Experiment& e : ex::all_experiments()) {
      std::cout << e.name << "\t" << e.description;
      if (!e.default_only.empty()) std::cout << " [default: " << describe(e.default_only) << "; --all: every variant]";
      std::cout << "\n";
    }
  });
  auto merge_dirs = std::make_shared<std::vector<std::string>>();
  auto merge_out = std::make_shared<std::string>();
  auto merge_runs = std::make_shared<std::size_t>(0);
  CLI::App* merge_cmd = cmd->add_subcommand("merge", "Join the shards, cell selections (--only) or run counts (--runs) of one sweep");
  merge_cmd->add_option("dirs", *merge_dirs, "output folders of shards or selections")->required();
  merge_cmd->add_option("--out", *merge_out, "merged output folder")->required();
  merge_cmd->add_option("--runs", *merge_runs,
                        "runs per cell of the joined sweep (default: the most any folder has); "
                        "more than the folders hold leaves the rest to resume");
  merge_cmd->callback([merge_dirs, merge_out, merge_runs] {
    merge(*merge_dirs, *merge_out, *merge_runs);
  });

  cmd->callback([cmd, args] {
    if (cmd->get_subcommands().empty()) {
      if (args->name.empty()) throw UsageError("experiment: give a NAME (or 'list')");
      if (args->out.empty()) throw UsageError("experiment: --out is required");
      run_experiment(*args);
    }
  });
}

RFIDSLAM_REGISTER_COMMAND("", add_experiment_command);

}  // namespace
}  // namespace rfidslam::app
