// Line-by-line parsing of text formats with checked numbers: every failure becomes an IoError
// reading "file:line: field: what is wrong". Also the shortest exact text form of a double.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace rfidslam::io {

/// The whole content of a file; throws IoError if it cannot be read.
std::string read_text_file(const std::filesystem::path& path);

/// Splits a text into lines (LF or CRLF), numbered from 1.
class LineReader {
 public:
  LineReader(std::string_view text, std::string source);

  /// Moves to the next line; false at the end of the text.
  bool next(std::string_view& line);
  std::size_t line_number() const { return line_number_; }
  const std::string& source() const { return source_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_number_ = 0;
  std::string source_;
};

/// True for a line holding only whitespace, or whose first non-blank character is '#'.
bool is_blank_or_comment(std::string_view line);

/// The whitespace-separated values of one line, converted with checks.
class Tokens {
 public:
  Tokens(std::string_view line, const std::string& source, std::size_t line_number);

  /// True when every value has been taken.
  bool done();
  /// The next value as text; "missing value" if the line ended.
  std::string_view word(std::string_view field);
  /// The next value as a finite double ("not a number", "not finite", "missing value").
  double real(std::string_view field);
  /// The next value as an integer.
  std::int64_t integer(std::string_view field);
  /// The next value as a non-negative integer.
  std::uint64_t natural(std::string_view field);
  /// Throws if values remain ("unexpected extra value").
  void finish();
  /// Throws IoError(source, line, field, message).
  [[noreturn]] void fail(std::string_view field, const std::string& message) const;

  std::size_t line_number() const { return line_number_; }
  const std::string& source() const { return source_; }

 private:
  void skip_blanks();

  std::string_view line_;
  std::size_t pos_ = 0;
  const std::string& source_;
  std::size_t line_number_;
};

/// The first value of the first line that is not blank or a comment; nullopt if none.
std::optional<std::string> first_record_word(const std::filesystem::path& path);

/// Parses the whole of `text` as a finite double; nullopt otherwise.
std::optional<double> parse_real(std::string_view text);
/// Parses the whole of `text` as a base-10 integer; nullopt otherwise.
std::optional<std::int64_t> parse_integer(std::string_view text);

/// The shortest text that reads back to exactly `value` (std::to_chars), e.g. "0.1", "1e-07".
std::string format_real(double value);
/// Appends format_real(value) to out.
void append_real(std::string& out, double value);

}  // namespace rfidslam::io
