#include "rfidslam/experiments/sweep.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <random>
#include <set>

#include "rfidslam/core/random.hpp"
#include "rfidslam/experiments/registry.hpp"
#include "rfidslam/experiments/table.hpp"

namespace rfidslam::experiments {
namespace {
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("rfidslam_sweep_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

// A run whose values depend only on its seed and parameters.
std::map<std::string, double> seeded_run(const RunSpec& spec) {
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return {{"error_m", u(rng) + std::stod(spec.params.at("noise"))}, {"tags", 50.0}};
}

std::vector<Params> two_cells() {
  return cartesian_cells({{"noise", {"1", "2"}}, {"map", {"small"}}});
}

TEST(Sweep, CartesianCellsEnumeratesEveryCombination) {
  const auto cells = cartesian_cells({{"a", {"1", "2"}}, {"b", {"x", "y", "z"}}});
  ASSERT_EQ(cells.size(), 6u);
  EXPECT_EQ(cells[0], (Params{{"a", "1"}, {"b", "x"}}));
  EXPECT_EQ(cells[5], (Params{{"a", "2"}, {"b", "z"}}));
}

TEST(Sweep, SelectCellsKeepsTheMatchingCellsInOrder) {
  const auto cells = cartesian_cells({{"a", {"1", "2", "3"}}, {"b", {"x", "y"}}});
  const auto selected = select_cells(cells, {{"a", {"3", "1"}}, {"b", {"y"}}});
  ASSERT_EQ(selected.size(), 2u);
  EXPECT_EQ(selected[0], (Params{{"a", "1"}, {"b", "y"}}));
  EXPECT_EQ(selected[1], (Params{{"a", "3"}, {"b", "y"}}));
  EXPECT_EQ(select_cells(cells, {}).size(), cells.size());
  EXPECT_THROW(select_cells(cells, {{"c", {"1"}}}), std::invalid_argument);
  EXPECT_THROW(select_cells(cells, {{"a", {"4"}}}), std::invalid_argument);
}

TEST(Sweep, PlanSeedsDependOnlyOnMasterSeedCellAndRepetition) {
  const auto a = make_plan(two_cells(), 3, 42);
  const auto b = make_plan(two_cells(), 3, 42);
  const auto c = make_plan(two_cells(), 3, 43);
  ASSERT_EQ(a.size(), 6u);
  std::set<std::uint64_t> seeds;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].seed, b[i].seed);
    EXPECT_NE(a[i].seed, c[i].seed);
    EXPECT_EQ(a[i].index, i);
    seeds.insert(a[i].seed);
  }
  EXPECT_EQ(seeds.size(), a.size());
  EXPECT_EQ(a[4].params.at("noise"), "2");
  EXPECT_EQ(a[4].repetition, 1u);
}

TEST(Sweep, SelectionsAndFewerRunsKeepEachRunsSeed) {
  const auto full = make_plan(two_cells(), 5, 42);
  const auto second_cell = make_plan(select_cells(two_cells(), {{"noise", {"2"}}}), 3, 42);
  ASSERT_EQ(second_cell.size(), 3u);
  for (const RunSpec& s : second_cell) {
    EXPECT_EQ(s.seed, full[5 + s.repetition].seed);
    EXPECT_EQ(s.params, full[5 + s.repetition].params);
  }
  EXPECT_EQ(cell_key(two_cells()[1]), "map=small;noise=2");
}

TEST(Sweep, SweepsOfDifferentCellsMergeIntoTheWholeSweep) {
  const auto whole_plan = make_plan(two_cells(), 3, 5);
  const fs::path whole = fresh_dir("sel_whole");
  const auto expected = run_sweep("test", whole_plan, seeded_run, {3, 5, 1, {0, 1}, {}}, whole);
  std::vector<fs::path> parts;
  for (const char* noise : {"2", "1"}) {
    parts.push_back(fresh_dir(std::string("sel_") + noise));
    const auto plan = make_plan(select_cells(two_cells(), {{"noise", {noise}}}), 3, 5);
    run_sweep("test", plan, seeded_run, {3, 5, 1, {0, 1}, {}}, parts.back());
  }
  const fs::path merged = fresh_dir("sel_merged");
  const auto got = merge_sweeps(parts, merged);
  ASSERT_EQ(got.size(), expected.size());
  // The union's plan lists the cells in order of first appearance: noise 2, then 1.
  for (const RunResult& r : got) {
    const std::size_t at = (r.spec.params.at("noise") == "1" ? 0 : 3) + r.spec.repetition;
    EXPECT_EQ(r.spec.seed, expected[at].spec.seed);
    EXPECT_EQ(r.values, expected[at].values);
  }
  EXPECT_EQ(read_manifest(merged).plan_size(), 6u);

  const fs::path other_seed = fresh_dir("sel_other_seed");
  run_sweep("test", make_plan(two_cells(), 3, 6), seeded_run, {3, 6, 1, {0, 1}, {}}, other_seed);
  EXPECT_THROW(merge_sweeps({whole, other_seed}, fresh_dir("sel_bad")), std::runtime_error);
  for (const auto& d : parts) fs::remove_all(d);
  for (const auto& d : {whole, merged, other_seed, fresh_dir("sel_bad")}) fs::remove_all(d);
}

TEST(Sweep, AFewerRunSweepMergedToMoreRunsAndResumedEqualsTheLargerSweep) {
  const fs::path big = fresh_dir("runs_big");
  const auto expected =
      run_sweep("test", make_plan(two_cells(), 5, 9), seeded_run, {5, 9, 1, {0, 1}, {}}, big);
  const fs::path small = fresh_dir("runs_small");
  run_sweep("test", make_plan(two_cells(), 2, 9), seeded_run, {2, 9, 1, {0, 1}, {}}, small);

  // The 2-run folder cannot be resumed with 5 runs: its files are indexed by the 2-run plan.
  EXPECT_THROW(
      run_sweep("test", make_plan(two_cells(), 5, 9), seeded_run, {5, 9, 1, {0, 1}, {}}, small),
      std::runtime_error);

  const fs::path extended = fresh_dir("runs_extended");
  EXPECT_EQ(merge_sweeps({small}, extended, 5).size(), 4u);
  EXPECT_EQ(read_manifest(extended).runs_per_cell, 5u);
  std::atomic<int> calls{0};
  const RunFunction counting = [&](const RunSpec& s) {
    ++calls;
    return seeded_run(s);
  };
  const auto got = run_sweep("test", make_plan(two_cells(), 5, 9), counting,
                             {5, 9, 1, {0, 1}, {}}, extended);
  EXPECT_EQ(calls.load(), 6);  // 3 new repetitions in each of the 2 cells
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].spec.seed, expected[i].spec.seed);
    EXPECT_EQ(got[i].values, expected[i].values);
  }

  // Folders of different run counts merge into the larger one; fewer runs truncate.
  EXPECT_EQ(merge_sweeps({small, big}, fresh_dir("runs_union")).size(), 10u);
  const auto first_two = merge_sweeps({big}, fresh_dir("runs_truncated"), 2);
  ASSERT_EQ(first_two.size(), 4u);
  EXPECT_EQ(first_two[3].values, expected[6].values);  // cell 2, repetition 1
  for (const char* d : {"runs_big", "runs_small", "runs_extended", "runs_union", "runs_truncated"}) {
    fs::remove_all(fresh_dir(d));
  }
}

TEST(Sweep, ShardsMergeIntoTheUnshardedResult) {
  const auto plan = make_plan(two_cells(), 5, 7);
  const fs::path whole = fresh_dir("whole");
  const auto expected = run_sweep("test", plan, seeded_run, {5, 7, 2, {0, 1}, {}}, whole);
  ASSERT_EQ(expected.size(), plan.size());

  std::vector<fs::path> shards;
  for (std::size_t k = 0; k < 3; ++k) {
    shards.push_back(fresh_dir("shard" + std::to_string(k)));
    const auto part = run_sweep("test", plan, seeded_run, {5, 7, 1, {k, 3}, {}}, shards.back());
    EXPECT_LT(part.size(), plan.size());
  }
  const fs::path merged = fresh_dir("merged");
  const auto got = merge_sweeps(shards, merged);
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].spec.seed, expected[i].spec.seed);
    EXPECT_EQ(got[i].values, expected[i].values);
  }
  for (const auto& d : shards) fs::remove_all(d);
  fs::remove_all(whole);
  fs::remove_all(merged);
}

TEST(Sweep, ResumeSkipsStoredRuns) {
  const auto plan = make_plan(two_cells(), 4, 1);
  const fs::path dir = fresh_dir("resume");
  std::atomic<int> calls{0};
  const RunFunction counting = [&](const RunSpec& s) {
    ++calls;
    return seeded_run(s);
  };
  run_sweep("test", plan, counting, {4, 1, 1, {0, 2}, {}}, dir);
  EXPECT_EQ(calls.load(), 4);
  const auto all = run_sweep("test", plan, counting, {4, 1, 2, {0, 1}, {}}, dir);
  EXPECT_EQ(calls.load(), 8);
  EXPECT_EQ(all.size(), 8u);
  EXPECT_EQ(missing_runs(all, plan.size()), 0u);
  fs::remove_all(dir);
}

TEST(Sweep, FailingRunsAreReportedAndOthersKept) {
  const auto plan = make_plan(two_cells(), 2, 1);
  const fs::path dir = fresh_dir("fail");
  const RunFunction flaky = [](const RunSpec& s) -> std::map<std::string, double> {
    if (s.index == 1) throw std::runtime_error("diverged");
    return seeded_run(s);
  };
  try {
    run_sweep("test", plan, flaky, {2, 1, 1, {0, 1}, {}}, dir);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("run 1: diverged"), std::string::npos);
  }
  EXPECT_EQ(
      missing_runs(run_sweep("test", plan, seeded_run, {2, 1, 1, {0, 1}, {}}, dir), plan.size()),
      0u);
  fs::remove_all(dir);
}

TEST(Sweep, RefusesAFolderOfAnotherSweep) {
  const fs::path dir = fresh_dir("other");
  run_sweep("a", make_plan(two_cells(), 1, 1), seeded_run, {1, 1, 1, {0, 1}, {}}, dir);
  EXPECT_THROW(run_sweep("b", make_plan(two_cells(), 1, 1), seeded_run, {1, 1, 1, {0, 1}, {}}, dir),
               std::runtime_error);
  EXPECT_THROW(run_sweep("a", make_plan(two_cells(), 1, 1), seeded_run, {1, 1, 1, {2, 2}, {}}, dir),
               std::invalid_argument);
  // Same experiment and plan size, other cells: resuming would mix two sweeps' runs.
  const auto others = cartesian_cells({{"noise", {"1", "3"}}, {"map", {"small"}}});
  EXPECT_THROW(run_sweep("a", make_plan(others, 1, 1), seeded_run, {1, 1, 1, {0, 1}, {}}, dir),
               std::runtime_error);
  fs::remove_all(dir);
}

TEST(Sweep, AFolderOfAnOlderManifestIsRefusedWithItsReason) {
  const fs::path dir = fresh_dir("old");
  fs::create_directories(dir);
  std::ofstream(dir / "manifest.json")
      << R"({"experiment": "a", "master_seed": 1, "runs_per_cell": 1, "plan_size": 2})";
  try {
    run_sweep("a", make_plan(two_cells(), 1, 1), seeded_run, {1, 1, 1, {0, 1}, {}}, dir);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no 'cells'"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(Registry, DefaultCellsAreThePapersProtocolUnlessSelectedOtherwise) {
  const Experiment& fig3ab = find_experiment("kleiner-fig3ab");
  const auto paper = planned_cells(fig3ab, {}, false);
  ASSERT_EQ(paper.size(), 15u);  // 3 maps x 5 noise levels
  for (const Params& cell : paper) {
    EXPECT_EQ(cell.at("tracker"), "odometry");
    EXPECT_EQ(cell.at("tour"), "search");
  }
  // --only names a variant's key: that key's default gives way, the others stay.
  const auto laser = planned_cells(fig3ab, {{"tracker", {"laser"}}, {"map", {"263"}}}, false);
  ASSERT_EQ(laser.size(), 5u);
  for (const Params& cell : laser) EXPECT_EQ(cell.at("drops"), "preset");
  EXPECT_EQ(planned_cells(fig3ab, {}, true).size(), fig3ab.cells().size());
  EXPECT_EQ(planned_cells(find_experiment("vorst-table3"), {}, false).size(),
            find_experiment("vorst-table3").cells().size());
  EXPECT_THROW(planned_cells(fig3ab, {{"robots", {"1"}}}, false), std::invalid_argument);
}

TEST(Table, SummarizeMatchesHandComputedValues) {
  const CellStat s = summarize({1.0, 2.0, 3.0, 4.0, std::nan("")});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.std, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_NEAR(s.ci95, 1.96 * std::sqrt(5.0 / 3.0) / 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
}

TEST(Table, RatioOfMeansMatchesHandComputedValues) {
  // a = {1, 2, 3}, b = {2, 2, 2}: R = 6 / 6 = 1, residuals a - R b = {-1, 0, 1} (sd 1), so the
  // half-width is 1.96 * 1 / (sqrt(3) * mean(b) = 2). The NaN pair is left out.
  const CellStat s = ratio_of_means({{1.0, 2.0}, {2.0, 2.0}, {3.0, 2.0}, {std::nan(""), 1.0}});
  EXPECT_EQ(s.count, 3u);
  EXPECT_DOUBLE_EQ(s.mean, 1.0);
  EXPECT_NEAR(s.ci95, 1.96 / (std::sqrt(3.0) * 2.0), 1e-12);
  // Not the mean of the ratios: a = {1, 1}, b = {1, 3} gives 2 / 4 = 0.5, where the mean of
  // 1 / 1 and 1 / 3 is 0.667.
  EXPECT_DOUBLE_EQ(ratio_of_means({{1.0, 1.0}, {1.0, 3.0}}).mean, 0.5);
  EXPECT_TRUE(std::isnan(ratio_of_means({}).mean));
  EXPECT_TRUE(std::isnan(ratio_of_means({{1.0, 0.0}}).mean));
}

TEST(Table, RatioOfMeansIntervalCoversTheTrueRatioNinetyFivePercentOfTheTime) {
  // Paired scores like the exploration's: b ~ N(2, 0.4), a = 0.9 b + N(0, 0.3), so the true
  // ratio of the means is 0.9. 1000 samples of 100 pairs each, seeded.
  Rng rng = make_rng(8, "ratio_of_means");
  std::normal_distribution<double> b_noise(2.0, 0.4);
  std::normal_distribution<double> a_noise(0.0, 0.3);
  int covered = 0;
  const int trials = 1000;
  for (int t = 0; t < trials; ++t) {
    std::vector<std::pair<double, double>> pairs;
    for (int i = 0; i < 100; ++i) {
      const double b = b_noise(rng);
      pairs.emplace_back(0.9 * b + a_noise(rng), b);
    }
    const CellStat s = ratio_of_means(pairs);
    covered += std::abs(s.mean - 0.9) <= s.ci95;
  }
  EXPECT_NEAR(double(covered) / trials, 0.95, 0.02) << covered;
}

TEST(Table, SummaryCsvHasOneRowPerCell) {
  const auto plan = make_plan(two_cells(), 3, 3);
  std::vector<RunResult> results;
  for (const auto& spec : plan) results.push_back({spec, seeded_run(spec)});
  const auto rows = summarize_by_cell(results);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].stats.at("tags").mean, 50.0);
  EXPECT_GT(rows[1].stats.at("error_m").mean, rows[0].stats.at("error_m").mean);
  const fs::path file = fresh_dir("csv") / "summary.csv";
  write_summary_csv(file, rows);
  std::ifstream in(file);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("map,noise,error_m_mean", 0), 0u) << header;
  int count = 0;
  while (std::getline(in, line)) ++count;
  EXPECT_EQ(count, 2);
  fs::remove_all(file.parent_path());
}

}  // namespace
}  // namespace rfidslam::experiments
