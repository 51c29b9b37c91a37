#include "rfidslam/experiments/table.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "files.hpp"

namespace rfidslam::experiments {
namespace fs = std::filesystem;

namespace {

std::string csv_number(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}

std::string csv_escape(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::vector<std::string> value_names(const std::vector<SummaryRow>& rows) {
  std::set<std::string> names;
  for (const SummaryRow& row : rows) {
    for (const auto& [name, stat] : row.stats) names.insert(name);
  }
  return {names.begin(), names.end()};
}

std::vector<std::string> param_names(const std::vector<Params>& cells) {
  std::set<std::string> names;
  for (const Params& p : cells) {
    for (const auto& [name, value] : p) names.insert(name);
  }
  return {names.begin(), names.end()};
}

}  // namespace

CellStat summarize(std::vector<double> values) {
  std::erase_if(values, [](double v) { return !std::isfinite(v); });
  CellStat s;
  s.count = values.size();
  if (values.empty()) {
    s.mean = s.std = s.ci95 = s.median = s.min = s.max = std::nan("");
    return s;
  }
  double sum = 0.0;
  for (const double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  double squares = 0.0;
  for (const double v : values) squares += (v - s.mean) * (v - s.mean);
  s.std = values.size() > 1 ? std::sqrt(squares / static_cast<double>(values.size() - 1)) : 0.0;
  s.ci95 = 1.96 * s.std / std::sqrt(static_cast<double>(values.size()));
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  s.median = n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  s.min = values.front();
  s.max = values.back();
  return s;
}

CellStat ratio_of_means(const std::vector<std::pair<double, double>>& pairs) {
  std::vector<std::pair<double, double>> finite;
  for (const auto& [a, b] : pairs) {
    if (std::isfinite(a) && std::isfinite(b)) finite.emplace_back(a, b);
  }
  CellStat s;
  s.count = finite.size();
  double sum_a = 0.0;
  double sum_b = 0.0;
  for (const auto& [a, b] : finite) {
    sum_a += a;
    sum_b += b;
  }
  if (finite.empty() || sum_b == 0.0) {
    s.mean = s.ci95 = std::nan("");
    return s;
  }
  s.mean = sum_a / sum_b;
  std::vector<double> residuals;  // a_i - R b_i, mean 0 by construction
  for (const auto& [a, b] : finite) residuals.push_back(a - s.mean * b);
  const double n = static_cast<double>(finite.size());
  s.ci95 = summarize(std::move(residuals)).ci95 / std::abs(sum_b / n);
  return s;
}

std::vector<SummaryRow> summarize_by_cell(const std::vector<RunResult>& results) {
  std::vector<Params> cells;
  std::vector<std::map<std::string, std::vector<double>>> values;
  for (const RunResult& r : results) {
    auto it = std::find(cells.begin(), cells.end(), r.spec.params);
    if (it == cells.end()) {
      cells.push_back(r.spec.params);
      values.emplace_back();
      it = cells.end() - 1;
    }
    auto& cell_values = values[static_cast<std::size_t>(it - cells.begin())];
    for (const auto& [name, v] : r.values) cell_values[name].push_back(v);
  }
  std::vector<SummaryRow> rows;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    SummaryRow row{cells[i], {}};
    for (auto& [name, v] : values[i]) row.stats[name] = summarize(v);
    rows.push_back(std::move(row));
  }
  return rows;
}

void write_summary_csv(const fs::path& path, const std::vector<SummaryRow>& rows) {
  std::vector<Params> cells;
  for (const SummaryRow& row : rows) cells.push_back(row.params);
  const std::vector<std::string> params = param_names(cells);
  const std::vector<std::string> names = value_names(rows);
  std::ostringstream out;
  std::string sep;
  for (const std::string& p : params) out << std::exchange(sep, ",") << csv_escape(p);
  for (const std::string& n : names) {
    for (const char* suffix : {"_mean", "_std", "_ci95", "_median", "_n"}) {
      out << std::exchange(sep, ",") << csv_escape(n + suffix);
    }
  }
  out << "\n";
  for (const SummaryRow& row : rows) {
    sep.clear();
    for (const std::string& p : params) {
      const auto it = row.params.find(p);
      out << std::exchange(sep, ",") << csv_escape(it == row.params.end() ? "" : it->second);
    }
    for (const std::string& n : names) {
      const auto it = row.stats.find(n);
      const CellStat s = it == row.stats.end() ? CellStat{} : it->second;
      out << "," << csv_number(s.mean) << "," << csv_number(s.std) << "," << csv_number(s.ci95)
          << "," << csv_number(s.median) << "," << s.count;
    }
    out << "\n";
  }
  write_file_creating_folders(path, out.str());
}

void write_runs_csv(const fs::path& path, const std::vector<RunResult>& results) {
  std::vector<Params> cells;
  std::set<std::string> name_set;
  for (const RunResult& r : results) {
    cells.push_back(r.spec.params);
    for (const auto& [name, v] : r.values) name_set.insert(name);
  }
  const std::vector<std::string> params = param_names(cells);
  std::ostringstream out;
  out << "index,repetition,seed";
  for (const std::string& p : params) out << "," << csv_escape(p);
  for (const std::string& n : name_set) out << "," << csv_escape(n);
  out << "\n";
  for (const RunResult& r : results) {
    out << r.spec.index << "," << r.spec.repetition << "," << r.spec.seed;
    for (const std::string& p : params) {
      const auto it = r.spec.params.find(p);
      out << "," << csv_escape(it == r.spec.params.end() ? "" : it->second);
    }
    for (const std::string& n : name_set) {
      const auto it = r.values.find(n);
      out << "," << (it == r.values.end() ? "" : csv_number(it->second));
    }
    out << "\n";
  }
  write_file_creating_folders(path, out.str());
}

}  // namespace rfidslam::experiments
