// Internal to the experiments module: whole files written atomically, folders created first.
#pragma once

#include <filesystem>
#include <string>

#include "rfidslam/io/atomic_file.hpp"

namespace rfidslam::experiments {

inline void write_file_creating_folders(const std::filesystem::path& path,
                                        const std::string& text) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  io::write_file_atomic(path, text);
}

}  // namespace rfidslam::experiments
