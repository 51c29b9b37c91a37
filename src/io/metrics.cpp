#include "rfidslam/io/metrics.hpp"

#include <cmath>

#include "rfidslam/core/version.hpp"
#include "rfidslam/io/atomic_file.hpp"

namespace rfidslam::io {
namespace {

nlohmann::ordered_json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

}  // namespace

nlohmann::ordered_json error_stats_json(const eval::ErrorStats& s) {
  return {{"mean", number_or_null(s.mean)},     {"std", number_or_null(s.std)},
          {"median", number_or_null(s.median)}, {"max", number_or_null(s.max)},
          {"rmse", number_or_null(s.rmse)},     {"count", s.count}};
}

Metrics::Metrics(std::string command) {
  json_["command"] = std::move(command);
  json_["version"] = rfidslam::version();
  json_["inputs"] = nlohmann::ordered_json::object();
  json_["counts"] = nlohmann::ordered_json::object();
  json_["errors"] = nlohmann::ordered_json::object();
  json_["timings_s"] = nlohmann::ordered_json::object();
  json_["results"] = nlohmann::ordered_json::object();
}

Metrics& Metrics::count(const std::string& key, std::size_t value) {
  json_["counts"][key] = value;
  return *this;
}

Metrics& Metrics::error(const std::string& key, const eval::ErrorStats& stats) {
  json_["errors"][key] = error_stats_json(stats);
  return *this;
}

Metrics& Metrics::timing(const std::string& key, double seconds) {
  json_["timings_s"][key] = number_or_null(seconds);
  return *this;
}

void Metrics::write(const std::filesystem::path& path) const { write_json(path, json_); }

}  // namespace rfidslam::io
