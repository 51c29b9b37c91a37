// JSON Lines helpers: JsonLineWriter builds one compact object per line with deterministic,
// exact number text; JsonRecord reads one object with typed, strict access (missing, wrong
// type, non-finite and unknown keys are IoErrors reading "file:line: key: what").
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <set>
#include <span>
#include <string>
#include <string_view>

namespace rfidslam::io {

/// Writes {"key":value,...} without spaces. Doubles and floats use their shortest exact text.
/// Throws std::invalid_argument naming the key for a non-finite number.
class JsonLineWriter {
 public:
  JsonLineWriter& real(std::string_view key, double value);
  JsonLineWriter& real32(std::string_view key, float value);
  JsonLineWriter& integer(std::string_view key, std::int64_t value);
  JsonLineWriter& natural(std::string_view key, std::uint64_t value);
  JsonLineWriter& boolean(std::string_view key, bool value);
  JsonLineWriter& text(std::string_view key, std::string_view value);
  JsonLineWriter& integers(std::string_view key, std::span<const std::int64_t> values);
  JsonLineWriter& reals32(std::string_view key, std::span<const float> values);
  /// A value that is already JSON text (a nested array or object).
  JsonLineWriter& raw(std::string_view key, std::string_view json);
  /// The object text, without newline.
  std::string str() const { return out_ + "}"; }

 private:
  void key(std::string_view name);
  std::string out_ = "{";
};

/// JSON text of a string (quoted, escaped).
std::string json_string(std::string_view value);

/// One JSON object read from a line, with strict typed access.
class JsonRecord {
 public:
  /// Parses `line`; throws IoError if it is not one JSON object.
  JsonRecord(std::string_view line, const std::string& source, std::size_t line_number);
  /// A nested object (e.g. an array element); `prefix` names it in errors ("antennas[0]").
  JsonRecord(const nlohmann::json& object, const std::string& source, std::size_t line_number,
             std::string prefix);

  double real(const std::string& key);
  float real32(const std::string& key);
  std::int64_t integer(const std::string& key);
  std::uint64_t natural(const std::string& key);
  bool boolean(const std::string& key);
  std::string text(const std::string& key);
  /// The array under key; "expected an array" otherwise.
  const nlohmann::json& array(const std::string& key);
  /// Converts an array element (field names it, e.g. "ranges_m[3]").
  double real_value(const nlohmann::json& value, const std::string& field) const;
  float real32_value(const nlohmann::json& value, const std::string& field) const;
  std::int64_t integer_value(const nlohmann::json& value, const std::string& field) const;
  bool has(const std::string& key) const { return object_.contains(key); }
  /// Throws if the object has a key nobody read.
  void finish() const;
  [[noreturn]] void fail(const std::string& field, const std::string& message) const;

  const std::string& source() const { return source_; }
  std::size_t line_number() const { return line_number_; }
  std::string path_of(const std::string& key) const;

 private:
  const nlohmann::json& take(const std::string& key);

  nlohmann::json object_;
  const std::string& source_;
  std::size_t line_number_;
  std::string prefix_;
  std::set<std::string> used_;
};

}  // namespace rfidslam::io
