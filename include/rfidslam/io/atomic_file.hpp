// Atomic output: whole files and whole folders are written under a temporary name and renamed
// into place when complete, so a failure never leaves a partial result. Also write_json.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string_view>

namespace rfidslam::io {

/// Writes `content` to `path` via a temporary sibling file and a rename. The parent folder
/// must exist. Throws IoError; on failure `path` is unchanged and no temporary file is left.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// Writes `value` as JSON (2-space indent, newline at the end) atomically.
void write_json(const std::filesystem::path& path, const nlohmann::json& value);
void write_json(const std::filesystem::path& path, const nlohmann::ordered_json& value);

/// An output folder that appears only when complete. Write into path(); commit() renames the
/// temporary folder to the target (replacing an existing folder of that name). Destroyed
/// without commit (e.g. by an exception), it removes the temporary folder.
class AtomicDirectory {
 public:
  /// Creates the temporary sibling folder; the parent of `target` must exist.
  explicit AtomicDirectory(std::filesystem::path target);
  ~AtomicDirectory();
  AtomicDirectory(const AtomicDirectory&) = delete;
  AtomicDirectory& operator=(const AtomicDirectory&) = delete;

  /// The temporary folder to write into.
  const std::filesystem::path& path() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }
  /// Moves the finished folder into place. Throws IoError.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

/// A fresh name beside `target` for temporary output: "<name>.tmp-<pid>-<n>".
std::filesystem::path temporary_sibling(const std::filesystem::path& target);

}  // namespace rfidslam::io
