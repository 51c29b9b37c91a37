// Config validation shared by the tags module's configs: each check appends its message to a
// "; "-separated list that validate() throws as one ConfigError.
#pragma once

#include <cmath>
#include <string>

namespace rfidslam::tags {

inline void add_error(const std::string& message, std::string& errors) {
  errors += (errors.empty() ? "" : "; ") + message;
}

inline void require_positive(double value, const char* name, std::string& errors) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    add_error(std::string(name) + " must be positive and finite", errors);
  }
}

}  // namespace rfidslam::tags
