// metrics.json: the one JSON object every result-producing command writes into its output
// folder (schema in docs/formats.md), so that scripts never parse log text.
#pragma once

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "rfidslam/eval/error_stats.hpp"

namespace rfidslam::io {

/// Builds a metrics.json object: command, version, inputs, counts, errors, timings, extra.
class Metrics {
 public:
  /// `command` is e.g. "rfidslam slam"; the rfidslam version is filled in.
  explicit Metrics(std::string command);

  /// What the command was given (paths, seed, config values).
  template <typename T>
  Metrics& input(const std::string& key, const T& value) {
    json_["inputs"][key] = value;
    return *this;
  }
  Metrics& count(const std::string& key, std::size_t value);
  /// An error summary; the key names quantity and unit, e.g. "position_m", "heading_deg".
  Metrics& error(const std::string& key, const eval::ErrorStats& stats);
  /// Wall time of a phase [s], e.g. "total", "optimise".
  Metrics& timing(const std::string& key, double seconds);
  /// Command-specific results, stored under "results".
  nlohmann::ordered_json& results() { return json_["results"]; }

  const nlohmann::ordered_json& json() const { return json_; }
  /// Writes the object atomically (io::write_json).
  void write(const std::filesystem::path& path) const;

 private:
  nlohmann::ordered_json json_;
};

/// {"mean", "std", "median", "max", "rmse", "count"}; NaN (no samples) becomes null.
nlohmann::ordered_json error_stats_json(const eval::ErrorStats& stats);

}  // namespace rfidslam::io
