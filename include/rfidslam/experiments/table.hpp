// Tables of sweep results: per cell, mean, standard deviation, 95 % confidence half-width
// and count of every measured value; written as CSV.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "rfidslam/experiments/sweep.hpp"

namespace rfidslam::experiments {

/// Summary of one value over the runs of one cell.
struct CellStat {
  double mean = 0.0;
  double std = 0.0;   ///< sample standard deviation (n - 1)
  double ci95 = 0.0;  ///< half-width of the 95 % confidence interval of the mean (normal)
  double median = 0.0;
  double min = 0.0;
  double max = 0.0;
  std::size_t count = 0;
};

CellStat summarize(std::vector<double> values);

/// The ratio of the means mean(a) / mean(b) of paired values (a_i, b_i), over the pairs where
/// both are finite, with its 95 % half-width by the delta method: R = sum a / sum b,
/// se = sd(a_i - R b_i) / (sqrt(n) mean(b)). Unlike the mean of the per-pair ratios a_i / b_i,
/// it is not pulled up by pairs whose b is small (Jensen), so "a reaches x % of b" reads as the
/// ratio of two bars. mean is NaN when no pair is finite or mean(b) is 0; only mean, ci95 and
/// count are set.
CellStat ratio_of_means(const std::vector<std::pair<double, double>>& pairs);

/// One row per cell (in order of first appearance), with a CellStat per value name.
struct SummaryRow {
  Params params;
  std::map<std::string, CellStat> stats;
};
std::vector<SummaryRow> summarize_by_cell(const std::vector<RunResult>& results);

/// Writes rows as CSV: the parameter columns, then <value>_mean, _std, _ci95, _median, _n.
void write_summary_csv(const std::filesystem::path& path, const std::vector<SummaryRow>& rows);

/// Writes every run as a CSV row: index, seed, parameters, values.
void write_runs_csv(const std::filesystem::path& path, const std::vector<RunResult>& results);

}  // namespace rfidslam::experiments
