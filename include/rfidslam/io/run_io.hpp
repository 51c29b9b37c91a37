// Reading and writing run folders: run.yaml plus one JSON Lines file per sensor stream
// (docs/formats.md).
#pragma once

#include <filesystem>

#include "rfidslam/core/run_data.hpp"

namespace rfidslam::io {

/// Reads a run folder. Missing stream files are empty streams; bad content throws IoError
/// naming file, line and field.
Run read_run(const std::filesystem::path& dir);

/// Writes a run folder: into a temporary sibling folder first, renamed when complete.
void write_run(const std::filesystem::path& dir, const Run& run);

}  // namespace rfidslam::io
