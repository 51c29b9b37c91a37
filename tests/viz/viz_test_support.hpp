// Helpers of the viz tests: a fresh temporary folder per test, reading PNG pixels back.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "rfidslam/viz/color.hpp"

namespace rfidslam::viz::testing {

/// A new empty folder under the system's temporary folder, removed on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// A PNG read back with Cairo; throws std::runtime_error if it is not a valid PNG.
class PngImage {
 public:
  explicit PngImage(const std::filesystem::path& path);
  int width() const { return width_; }
  int height() const { return height_; }
  Rgb8 at(int x, int y) const;
  /// How many pixels have exactly this colour.
  std::size_t count(const Rgb8& color) const;

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint32_t> pixels_;
};

std::string read_file(const std::filesystem::path& path);

}  // namespace rfidslam::viz::testing
