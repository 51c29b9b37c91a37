#include "rfidslam/io/text_reader.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>

#include "rfidslam/core/errors.hpp"

namespace rfidslam::io {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// from_chars accepts "inf" and "nan"; we report those as not finite rather than "not a number".
bool looks_non_finite(std::string_view text) {
  std::string lower;
  for (char c : text) lower += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos;
}

// from_chars rejects a leading '+', which C's strtod (and so g2o) accepts.
std::string_view strip_plus(std::string_view text) {
  if (text.size() > 1 && text.front() == '+' && text[1] != '-') text.remove_prefix(1);
  return text;
}

}  // namespace

std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string(), 0, "", "cannot open file");
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) throw IoError(path.string(), 0, "", "read error");
  return std::move(content).str();
}

std::optional<std::string> first_record_word(const std::filesystem::path& path) {
  const std::string text = read_text_file(path);
  LineReader lines(text, path.string());
  std::string_view line;
  while (lines.next(line)) {
    if (is_blank_or_comment(line)) continue;
    Tokens t(line, lines.source(), lines.line_number());
    return std::string(t.word("record"));
  }
  return std::nullopt;
}

LineReader::LineReader(std::string_view text, std::string source)
    : text_(text), source_(std::move(source)) {}

bool LineReader::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  const std::size_t end = text_.find('\n', pos_);
  const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
  line = text_.substr(pos_, stop - pos_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos_ = stop + 1;
  ++line_number_;
  return true;
}

bool is_blank_or_comment(std::string_view line) {
  for (char c : line) {
    if (is_blank(c)) continue;
    return c == '#';
  }
  return true;
}

Tokens::Tokens(std::string_view line, const std::string& source, std::size_t line_number)
    : line_(line), source_(source), line_number_(line_number) {}

void Tokens::skip_blanks() {
  while (pos_ < line_.size() && is_blank(line_[pos_])) ++pos_;
}

bool Tokens::done() {
  skip_blanks();
  return pos_ >= line_.size();
}

std::string_view Tokens::word(std::string_view field) {
  skip_blanks();
  if (pos_ >= line_.size()) fail(field, "missing value (line ends early)");
  const std::size_t begin = pos_;
  while (pos_ < line_.size() && !is_blank(line_[pos_])) ++pos_;
  return line_.substr(begin, pos_ - begin);
}

double Tokens::real(std::string_view field) {
  const std::string_view text = word(field);
  if (const auto value = parse_real(text)) return *value;
  if (looks_non_finite(text)) fail(field, "'" + std::string(text) + "' is not finite");
  fail(field, "'" + std::string(text) + "' is not a number");
}

std::int64_t Tokens::integer(std::string_view field) {
  const std::string_view text = word(field);
  if (const auto value = parse_integer(text)) return *value;
  fail(field, "'" + std::string(text) + "' is not an integer");
}

std::uint64_t Tokens::natural(std::string_view field) {
  const std::int64_t value = integer(field);
  if (value < 0) fail(field, "must not be negative, got " + std::to_string(value));
  return static_cast<std::uint64_t>(value);
}

void Tokens::finish() {
  if (done()) return;
  const std::string_view extra = word("");
  fail("", "unexpected extra value '" + std::string(extra) + "'");
}

void Tokens::fail(std::string_view field, const std::string& message) const {
  throw IoError(source_, line_number_, std::string(field), message);
}

std::optional<double> parse_real(std::string_view text) {
  text = strip_plus(text);
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc{} || ptr != end || text.empty() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<std::int64_t> parse_integer(std::string_view text) {
  text = strip_plus(text);
  std::int64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc{} || ptr != end || text.empty()) return std::nullopt;
  return value;
}

void append_real(std::string& out, double value) {
  std::array<char, 32> buffer{};
  const auto [ptr, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  out.append(buffer.data(), ptr);
  (void)ec;  // 32 characters always hold the shortest form of a double
}

std::string format_real(double value) {
  std::string out;
  append_real(out, value);
  return out;
}

}  // namespace rfidslam::io
