#include "rfidslam/experiments/datasets.hpp"

#include <cstdlib>
#include <stdexcept>

namespace rfidslam::experiments {
namespace fs = std::filesystem;

fs::path datasets_dir() {
  const char* env = std::getenv("RFIDSLAM_DATASETS");
  return env != nullptr ? fs::path(env) : fs::path("../shared/datasets");
}

fs::path dataset_map_yaml(const std::string& name) {
  const fs::path dir = datasets_dir() / "maps" / name;
  if (!fs::is_directory(dir)) {
    throw std::runtime_error("map " + name + " not found under " + dir.string() +
                             " (set RFIDSLAM_DATASETS to the shared datasets folder)");
  }
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".yaml") return entry.path();
  }
  throw std::runtime_error("no map YAML in " + dir.string());
}

}  // namespace rfidslam::experiments
