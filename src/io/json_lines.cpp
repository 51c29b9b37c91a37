#include "rfidslam/io/json_lines.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/text_reader.hpp"

namespace rfidslam::io {
namespace {

void append_float(std::string& out, float value) {
  std::array<char, 24> buffer{};
  const auto [ptr, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  out.append(buffer.data(), ptr);
  (void)ec;  // 24 characters always hold the shortest form of a float
}

void require_finite(std::string_view key, double value) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string(key) + ": cannot write a non-finite number");
  }
}

const char* type_name(const nlohmann::json& v) { return v.type_name(); }

}  // namespace

std::string json_string(std::string_view value) { return nlohmann::json(value).dump(); }

void JsonLineWriter::key(std::string_view name) {
  if (out_.size() > 1) out_ += ',';
  out_ += '"';
  out_ += name;
  out_ += "\":";
}

JsonLineWriter& JsonLineWriter::real(std::string_view k, double value) {
  require_finite(k, value);
  key(k);
  append_real(out_, value);
  return *this;
}

JsonLineWriter& JsonLineWriter::real32(std::string_view k, float value) {
  require_finite(k, value);
  key(k);
  append_float(out_, value);
  return *this;
}

JsonLineWriter& JsonLineWriter::integer(std::string_view k, std::int64_t value) {
  key(k);
  out_ += std::to_string(value);
  return *this;
}

JsonLineWriter& JsonLineWriter::natural(std::string_view k, std::uint64_t value) {
  key(k);
  out_ += std::to_string(value);
  return *this;
}

JsonLineWriter& JsonLineWriter::boolean(std::string_view k, bool value) {
  key(k);
  out_ += value ? "true" : "false";
  return *this;
}

JsonLineWriter& JsonLineWriter::text(std::string_view k, std::string_view value) {
  key(k);
  out_ += json_string(value);
  return *this;
}

JsonLineWriter& JsonLineWriter::integers(std::string_view k, std::span<const std::int64_t> values) {
  key(k);
  out_ += '[';
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out_ += ',';
    out_ += std::to_string(values[i]);
  }
  out_ += ']';
  return *this;
}

JsonLineWriter& JsonLineWriter::reals32(std::string_view k, std::span<const float> values) {
  for (const float v : values) require_finite(k, v);
  key(k);
  out_ += '[';
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out_ += ',';
    append_float(out_, values[i]);
  }
  out_ += ']';
  return *this;
}

JsonLineWriter& JsonLineWriter::raw(std::string_view k, std::string_view json) {
  key(k);
  out_ += json;
  return *this;
}

JsonRecord::JsonRecord(std::string_view line, const std::string& source, std::size_t line_number)
    : source_(source), line_number_(line_number) {
  try {
    object_ = nlohmann::json::parse(line);
  } catch (const nlohmann::json::exception& e) {
    fail("", std::string("invalid JSON: ") + e.what());
  }
  if (!object_.is_object()) fail("", std::string("expected a JSON object, got ") +
                                         type_name(object_));
}

JsonRecord::JsonRecord(const nlohmann::json& object, const std::string& source,
                       std::size_t line_number, std::string prefix)
    : object_(object), source_(source), line_number_(line_number), prefix_(std::move(prefix)) {
  if (!object_.is_object()) fail("", std::string("expected a JSON object, got ") +
                                         type_name(object_));
}

std::string JsonRecord::path_of(const std::string& key) const {
  if (prefix_.empty()) return key;
  return key.empty() ? prefix_ : prefix_ + "." + key;
}

void JsonRecord::fail(const std::string& field, const std::string& message) const {
  throw IoError(source_, line_number_, path_of(field), message);
}

const nlohmann::json& JsonRecord::take(const std::string& key) {
  const auto it = object_.find(key);
  if (it == object_.end()) fail(key, "missing key");
  used_.insert(key);
  return *it;
}

double JsonRecord::real_value(const nlohmann::json& v, const std::string& field) const {
  if (!v.is_number()) fail(field, std::string("expected a number, got ") + type_name(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(field, "number is not finite");
  return x;
}

float JsonRecord::real32_value(const nlohmann::json& v, const std::string& field) const {
  const double x = real_value(v, field);
  if (std::abs(x) > std::numeric_limits<float>::max()) fail(field, "number is out of range");
  return static_cast<float>(x);
}

std::int64_t JsonRecord::integer_value(const nlohmann::json& v, const std::string& field) const {
  if (v.is_number_unsigned()) {
    if (v.get<std::uint64_t>() > static_cast<std::uint64_t>(
                                     std::numeric_limits<std::int64_t>::max())) {
      fail(field, "integer is out of range");
    }
    return static_cast<std::int64_t>(v.get<std::uint64_t>());
  }
  if (!v.is_number_integer()) fail(field, std::string("expected an integer, got ") + type_name(v));
  return v.get<std::int64_t>();
}

double JsonRecord::real(const std::string& key) { return real_value(take(key), key); }

float JsonRecord::real32(const std::string& key) { return real32_value(take(key), key); }

std::int64_t JsonRecord::integer(const std::string& key) { return integer_value(take(key), key); }

std::uint64_t JsonRecord::natural(const std::string& key) {
  const nlohmann::json& v = take(key);
  if (v.is_number_unsigned()) return v.get<std::uint64_t>();
  if (v.is_number_integer()) fail(key, "must not be negative");
  fail(key, std::string("expected a non-negative integer, got ") + type_name(v));
}

bool JsonRecord::boolean(const std::string& key) {
  const nlohmann::json& v = take(key);
  if (!v.is_boolean()) fail(key, std::string("expected true or false, got ") + type_name(v));
  return v.get<bool>();
}

std::string JsonRecord::text(const std::string& key) {
  const nlohmann::json& v = take(key);
  if (!v.is_string()) fail(key, std::string("expected a string, got ") + type_name(v));
  return v.get<std::string>();
}

const nlohmann::json& JsonRecord::array(const std::string& key) {
  const nlohmann::json& v = take(key);
  if (!v.is_array()) fail(key, std::string("expected an array, got ") + type_name(v));
  return v;
}

void JsonRecord::finish() const {
  for (const auto& [key, value] : object_.items()) {
    if (!used_.contains(key)) fail(key, "unknown key");
  }
}

}  // namespace rfidslam::io
