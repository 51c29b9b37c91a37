// Exceptions for file, parse and configuration problems, carrying where they happened.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace rfidslam {

/// A file could not be read or written, or its content is malformed.
/// what() reads "file:line: field: message" (line and field when known).
class IoError : public std::runtime_error {
 public:
  IoError(const std::string& file, std::size_t line, const std::string& field,
          const std::string& message);
  explicit IoError(const std::string& message) : std::runtime_error(message) {}
};

/// A configuration value is missing, unknown or out of range. what() names the field.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace rfidslam
