#include "rfidslam/io/yaml_fields.hpp"

#include <charconv>
#include <cmath>
#include <limits>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/text_reader.hpp"

namespace rfidslam::io {
namespace {

std::string located(const std::string& source, const YAML::Mark& mark) {
  if (mark.line < 0) return source;
  return source + ":" + std::to_string(mark.line + 1);
}

std::string scalar_text(const YAML::Node& n) {
  return n.IsScalar() ? "'" + n.Scalar() + "'" : std::string("a non-scalar");
}

template <typename Int>
Int checked_integer(std::int64_t v, const YamlFields& f, const YAML::Node& n,
                    const std::string& key) {
  if (v < static_cast<std::int64_t>(std::numeric_limits<Int>::min()) ||
      static_cast<std::uint64_t>(v) > static_cast<std::uint64_t>(std::numeric_limits<Int>::max())) {
    f.fail(n, key, "integer " + std::to_string(v) + " is out of range");
  }
  return static_cast<Int>(v);
}

}  // namespace

YAML::Node load_yaml_text(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw IoError(source, static_cast<std::size_t>(e.mark.line + 1), "",
                  "invalid YAML: " + e.msg);
  }
}

YAML::Node load_yaml_file(const std::filesystem::path& path) {
  return load_yaml_text(read_text_file(path), path.string());
}

YamlFields::YamlFields(const YAML::Node& node, std::string source, std::string prefix)
    : node_(node), source_(std::move(source)), prefix_(std::move(prefix)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    throw ConfigError(located(source_, node_.Mark()) + ": " +
                      (prefix_.empty() ? std::string("top level") : prefix_) +
                      ": expected a mapping of key: value");
  }
}

std::string YamlFields::path_of(const std::string& key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

void YamlFields::fail(const YAML::Node& at, const std::string& key,
                      const std::string& message) const {
  // A key that is absent has no position: point at the mapping instead.
  const YAML::Mark mark = at.IsDefined() ? at.Mark() : (node_ ? node_.Mark() : YAML::Mark::null_mark());
  throw ConfigError(located(source_, mark) + ": " + path_of(key) + ": " + message);
}

void YamlFields::fail_missing(const std::string& key) const {
  throw ConfigError(located(source_, node_ ? node_.Mark() : YAML::Mark::null_mark()) + ": " +
                    path_of(key) + ": required key is missing");
}

bool YamlFields::has(const std::string& key) const {
  const YAML::Node& map = node_;  // const: lookups never insert
  return map && map.IsMap() && map[key];
}

YAML::Node YamlFields::take(const std::string& key) {
  if (!node_ || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  used_.insert(key);
  const YAML::Node& map = node_;  // const: lookups never insert
  const YAML::Node n = map[key];
  return n ? n : YAML::Node(YAML::NodeType::Undefined);
}

YamlFields YamlFields::child(const std::string& key) {
  const YAML::Node n = take(key);
  return YamlFields(n ? n : YAML::Node(), source_, path_of(key));
}

void YamlFields::finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    if (used_.contains(key)) continue;
    std::string known;
    for (const std::string& k : used_) known += (known.empty() ? "" : ", ") + k;
    fail(entry.first, key, "unknown key (known keys: " + (known.empty() ? "none" : known) + ")");
  }
}

double YamlFields::number(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(n, key, "expected a number, got " + scalar_text(n));
  const std::string& s = n.Scalar();
  if (const auto v = parse_real(s)) return *v;
  if (s == ".inf" || s == "-.inf" || s == ".nan" || s == ".NaN" || s == ".Inf") {
    fail(n, key, "number must be finite, got '" + s + "'");
  }
  fail(n, key, "expected a number, got '" + s + "'");
}

std::vector<double> YamlFields::numbers(const YAML::Node& n, const std::string& key,
                                        std::size_t count) const {
  if (!n.IsSequence() || n.size() != count) {
    fail(n, key, "expected a list of " + std::to_string(count) + " numbers");
  }
  std::vector<double> v(count);
  for (std::size_t i = 0; i < count; ++i) v[i] = number(n[i], key);
  return v;
}

void YamlFields::decode(const YAML::Node& n, const std::string& key, bool& out) const {
  const std::string s = n.IsScalar() ? n.Scalar() : "";
  if (s == "true" || s == "True" || s == "TRUE") {
    out = true;
  } else if (s == "false" || s == "False" || s == "FALSE") {
    out = false;
  } else {
    fail(n, key, "expected true or false, got " + scalar_text(n));
  }
}

void YamlFields::decode(const YAML::Node& n, const std::string& key, double& out) const {
  out = number(n, key);
}

void YamlFields::decode(const YAML::Node& n, const std::string& key, float& out) const {
  const double v = number(n, key);
  if (std::abs(v) > std::numeric_limits<float>::max()) fail(n, key, "number is out of range");
  out = static_cast<float>(v);
}

void YamlFields::decode(const YAML::Node& n, const std::string& key, std::int64_t& out) const {
  const auto v = n.IsScalar() ? parse_integer(n.Scalar()) : std::nullopt;
  if (!v) fail(n, key, "expected an integer, got " + scalar_text(n));
  out = *v;
}

void YamlFields::decode(const YAML::Node& n, const std::string& key, std::uint64_t& out) const {
  const std::string s = n.IsScalar() ? n.Scalar() : "";
  std::uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc{} || ptr != s.data() + s.size()) {
    fail(n, key, "expected a non-negative integer, got " + scalar_text(n));
  }
  out = v;
}

void YamlFields::decode(const YAML::Node& n, const std::string& key, int& out) const {
  std::int64_t v = 0;
  decode(n, key, v);
  out = checked_integer<int>(v, *this, n, key);
}

void YamlFields::decode(const YAML::Node& n, const std::string& key, unsigned& out) const {
  std::int64_t v = 0;
  decode(n, key, v);
  out = checked_integer<unsigned>(v, *this, n, key);
}

void YamlFields::decode(const YAML::Node& n, const std::string& key, std::string& out) const {
  if (!n.IsScalar()) fail(n, key, "expected text");
  out = n.Scalar();
}

void YamlFields::decode(const YAML::Node& n, const std::string& key, Vec2& out) const {
  const std::vector<double> v = numbers(n, key, 2);
  out = Vec2(v[0], v[1]);
}

void YamlFields::decode(const YAML::Node& n, const std::string& key, Pose2& out) const {
  const std::vector<double> v = numbers(n, key, 3);
  out = Pose2(v[0], v[1], v[2]);
}

void YamlFields::decode(const YAML::Node& n, const std::string& key,
                        std::map<std::string, std::string>& out) const {
  if (!n.IsMap()) fail(n, key, "expected a mapping of key: value");
  std::map<std::string, std::string> values;
  for (const auto& entry : n) {
    if (!entry.second.IsScalar()) fail(entry.second, key, "values must be text");
    values[entry.first.Scalar()] = entry.second.Scalar();
  }
  out = std::move(values);
}

std::string yaml_quoted(const std::string& text) {
  YAML::Emitter e;
  e << YAML::DoubleQuoted << text;
  return e.c_str();
}

std::string yaml_real(double value) {
  std::string text = format_real(value);
  const std::size_t e = text.find('e');
  if (e != std::string::npos && text.find('.') == std::string::npos) text.insert(e, ".0");
  return text;
}

std::string yaml_reals(std::initializer_list<double> values) {
  std::string out = "[";
  for (const double v : values) {
    if (out.size() > 1) out += ", ";
    out += yaml_real(v);
  }
  return out + "]";
}

}  // namespace rfidslam::io
