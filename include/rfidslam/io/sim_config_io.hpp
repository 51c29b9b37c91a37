// Simulated-robot configuration files (YAML, strict: unknown keys are errors) and waypoint
// files (one "x y" pair per line, metres in the world frame; '#' starts a comment).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "rfidslam/core/types.hpp"
#include "rfidslam/sim/robot_config.hpp"

namespace rfidslam::io {

/// Reads a robot config: `preset: NAME` (default "default") sets the starting point,
/// `noise_level: NAME` replaces the encoder noise by a named level, and every other key
/// overrides one field (names as in sim::RobotConfig, e.g. laser.max_range_m). Validated.
/// Throws IoError / ConfigError ("file:line: key.path: message").
sim::RobotConfig load_robot_config(const std::filesystem::path& path);
/// The same from YAML text; `source` names it in errors.
sim::RobotConfig parse_robot_config(const std::string& text, const std::string& source);
/// The config as YAML that parse_robot_config reads back to the same values.
std::string robot_config_yaml(const sim::RobotConfig& config);

/// Reads a waypoint file. Throws IoError with file:line for a malformed line or no points.
std::vector<Vec2> read_waypoints(const std::filesystem::path& path);
/// Parses waypoint text; `source` names it in errors.
std::vector<Vec2> parse_waypoints(const std::string& text, const std::string& source);

}  // namespace rfidslam::io
