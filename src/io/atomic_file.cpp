#include "rfidslam/io/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <string>
#include <system_error>

#include "rfidslam/core/errors.hpp"

namespace rfidslam::io {
namespace fs = std::filesystem;
namespace {

std::filesystem::path parent_folder(const fs::path& target) {
  const fs::path parent = target.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

void require_parent(const fs::path& target) {
  std::error_code ec;
  if (!fs::is_directory(parent_folder(target), ec)) {
    throw IoError(target.string(), 0, "", "output folder " + parent_folder(target).string() +
                                              " does not exist");
  }
}

void write_content(const fs::path& path, std::string_view content, const fs::path& target) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw IoError(target.string(), 0, "", "cannot create file");
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  out.close();
  if (!out) throw IoError(target.string(), 0, "", "write failed (disk full?)");
}

void remove_quietly(const fs::path& path) {
  std::error_code ec;
  fs::remove_all(path, ec);
}

}  // namespace

fs::path temporary_sibling(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  const std::string name = target.filename().string() + ".tmp-" + std::to_string(::getpid()) +
                           "-" + std::to_string(counter++);
  return parent_folder(target) / name;
}

void write_file_atomic(const fs::path& path, std::string_view content) {
  require_parent(path);
  const fs::path temp = temporary_sibling(path);
  try {
    write_content(temp, content, path);
    std::error_code ec;
    fs::rename(temp, path, ec);
    if (ec) throw IoError(path.string(), 0, "", "cannot rename into place: " + ec.message());
  } catch (...) {
    remove_quietly(temp);
    throw;
  }
}

void write_json(const fs::path& path, const nlohmann::json& value) {
  write_file_atomic(path, value.dump(2) + "\n");
}

void write_json(const fs::path& path, const nlohmann::ordered_json& value) {
  write_file_atomic(path, value.dump(2) + "\n");
}

AtomicDirectory::AtomicDirectory(fs::path target) : target_(std::move(target)) {
  require_parent(target_);
  temp_ = temporary_sibling(target_);
  std::error_code ec;
  if (!fs::create_directory(temp_, ec) || ec) {
    throw IoError(target_.string(), 0, "", "cannot create temporary folder " + temp_.string());
  }
}

AtomicDirectory::~AtomicDirectory() {
  if (!committed_) remove_quietly(temp_);
}

void AtomicDirectory::commit() {
  if (committed_) return;
  std::error_code ec;
  // A folder cannot be renamed over a non-empty one: move the old one aside first, so that at
  // every instant the target is either the old complete folder or the new one.
  const bool replacing = fs::exists(target_, ec);
  const fs::path old = replacing ? temporary_sibling(target_) : fs::path{};
  if (replacing) {
    fs::rename(target_, old, ec);
    if (ec) throw IoError(target_.string(), 0, "", "cannot move old folder aside: " + ec.message());
  }
  fs::rename(temp_, target_, ec);
  if (ec) {
    const std::string reason = ec.message();
    if (replacing) fs::rename(old, target_, ec);
    throw IoError(target_.string(), 0, "", "cannot rename folder into place: " + reason);
  }
  committed_ = true;
  if (replacing) remove_quietly(old);
}

}  // namespace rfidslam::io
