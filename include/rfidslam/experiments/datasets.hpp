// The shared datasets folder (read-only, never copied into the repo): $RFIDSLAM_DATASETS, else
// ../shared/datasets relative to the working directory.
#pragma once

#include <filesystem>
#include <string>

namespace rfidslam::experiments {

/// The datasets folder.
std::filesystem::path datasets_dir();

/// The map_server YAML of map folder `name` under datasets_dir()/maps. Throws
/// std::runtime_error naming the folder when the map or its YAML is missing.
std::filesystem::path dataset_map_yaml(const std::string& name);

}  // namespace rfidslam::experiments
