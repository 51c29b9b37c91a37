// Strict YAML reading of config structs: YamlFields reads a mapping's keys into fields that
// keep their defaults when a key is missing, and finish() rejects every key nobody asked for
// (a typo), with a ConfigError reading "file:line: key.path: what is wrong".
//
//   YamlFields fields(node, "ekf.yaml");
//   fields.get("sigma_v", cfg.sigma_v);
//   fields.get("sigma_w", cfg.sigma_w);
//   fields.finish();
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "rfidslam/core/pose2.hpp"
#include "rfidslam/core/types.hpp"

namespace rfidslam::io {

/// Parses a YAML file; throws IoError ("file:line: ...") if it cannot be read or parsed.
YAML::Node load_yaml_file(const std::filesystem::path& path);
/// Parses YAML text; `source` names it in errors.
YAML::Node load_yaml_text(const std::string& text, const std::string& source = "<yaml>");

/// The keys of one YAML mapping, read into typed fields. A null node counts as an empty map.
class YamlFields {
 public:
  /// Throws ConfigError if `node` is neither a mapping nor null. `prefix` is the key path of
  /// this mapping inside the file ("" at the top), used in messages.
  YamlFields(const YAML::Node& node, std::string source, std::string prefix = "");

  /// Reads `key` into `value` if present (else `value` keeps its default).
  /// Supported: bool, integers, double, float, std::string, Vec2 ([x, y]),
  /// Pose2 ([x, y, yaw]), std::vector of those, std::map<std::string, std::string>.
  /// Numbers must be finite; integers must fit; a wrong type names the key.
  template <typename T>
  void get(const std::string& key, T& value) {
    if (const YAML::Node n = take(key)) decode(n, key, value);
  }
  /// Like get, but a missing key is a ConfigError.
  template <typename T>
  void require(const std::string& key, T& value) {
    const YAML::Node n = take(key);
    if (!n) fail_missing(key);
    decode(n, key, value);
  }
  /// True if the mapping has `key` (does not mark it as used).
  bool has(const std::string& key) const;
  /// The fields of a nested mapping `key` (an empty one if absent); marks `key` used.
  YamlFields child(const std::string& key);
  /// Throws ConfigError naming the first key that no get/require/child asked for.
  void finish() const;

  const std::string& source() const { return source_; }
  /// "prefix.key", for messages.
  std::string path_of(const std::string& key) const;
  /// Throws ConfigError("source:line: key.path: message") at the node's line.
  [[noreturn]] void fail(const YAML::Node& at, const std::string& key,
                         const std::string& message) const;

 private:
  YAML::Node take(const std::string& key);
  [[noreturn]] void fail_missing(const std::string& key) const;

  void decode(const YAML::Node& n, const std::string& key, bool& out) const;
  void decode(const YAML::Node& n, const std::string& key, double& out) const;
  void decode(const YAML::Node& n, const std::string& key, float& out) const;
  void decode(const YAML::Node& n, const std::string& key, std::int64_t& out) const;
  void decode(const YAML::Node& n, const std::string& key, std::uint64_t& out) const;
  void decode(const YAML::Node& n, const std::string& key, int& out) const;
  void decode(const YAML::Node& n, const std::string& key, unsigned& out) const;
  void decode(const YAML::Node& n, const std::string& key, std::string& out) const;
  void decode(const YAML::Node& n, const std::string& key, Vec2& out) const;
  void decode(const YAML::Node& n, const std::string& key, Pose2& out) const;
  void decode(const YAML::Node& n, const std::string& key,
              std::map<std::string, std::string>& out) const;
  template <typename T>
  void decode(const YAML::Node& n, const std::string& key, std::vector<T>& out) const {
    if (!n.IsSequence()) fail(n, key, "expected a list");
    std::vector<T> values(n.size());
    for (std::size_t i = 0; i < n.size(); ++i) {
      decode(n[i], key + "[" + std::to_string(i) + "]", values[i]);
    }
    out = std::move(values);
  }
  double number(const YAML::Node& n, const std::string& key) const;
  std::vector<double> numbers(const YAML::Node& n, const std::string& key,
                              std::size_t count) const;

  YAML::Node node_;
  std::string source_;
  std::string prefix_;
  std::set<std::string> used_;
};

/// A YAML scalar as text that YAML reads back unchanged: double-quoted, escaped.
std::string yaml_quoted(const std::string& text);
/// A number as exact YAML text that YAML 1.1 readers (PyYAML) also see as a float:
/// format_real with ".0" before a bare exponent ("1.0e-07").
std::string yaml_real(double value);
/// "[a, b, c]" of yaml_real values.
std::string yaml_reals(std::initializer_list<double> values);

}  // namespace rfidslam::io
