#include "rfidslam/core/errors.hpp"

namespace rfidslam {
namespace {

std::string located(const std::string& file, std::size_t line, const std::string& field,
                    const std::string& message) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line);
  out += ": ";
  if (!field.empty()) out += field + ": ";
  return out + message;
}

}  // namespace

IoError::IoError(const std::string& file, std::size_t line, const std::string& field,
                 const std::string& message)
    : std::runtime_error(located(file, line, field, message)) {}

}  // namespace rfidslam
