// TUM trajectory files ("t x y z qx qy qz qw" per line, '#' comments), as read by the evo
// tool. Planar poses are written with z = 0 and a rotation about z; reading a 3D file keeps
// x, y and the heading (yaw of the rotation).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "rfidslam/core/run_data.hpp"

namespace rfidslam::io {

/// Reads a TUM file. Throws IoError("file:line: field: what") for bad numbers, wrong value
/// counts, a quaternion whose norm is not 1 (within 1e-3) or times that go backwards.
std::vector<StampedPose> read_tum(const std::filesystem::path& path);
std::vector<StampedPose> parse_tum(std::string_view text, const std::string& source = "<tum>");

/// Writes a TUM file atomically, every number at full precision.
void write_tum(const std::filesystem::path& path, const std::vector<StampedPose>& poses);
std::string format_tum(const std::vector<StampedPose>& poses);

}  // namespace rfidslam::io
