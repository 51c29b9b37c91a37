// World files: a folder with world.yaml, a ROS map (map.yaml + map.pgm, occupancy for other
// tools), a raw material map (materials.yaml + materials.pgm), and CSV lists of slip-zone
// rectangles, UHF tags, HF tags and victims (docs/formats.md, "World files"). Also worlds from
// plain ROS map_server YAMLs.
#pragma once

#include <filesystem>

#include "rfidslam/world/from_map.hpp"
#include "rfidslam/world/world.hpp"

namespace rfidslam::io {

/// Writes the world folder `dir` atomically (it appears only when complete; an existing
/// folder of that name is replaced). The parent folder must exist. Throws IoError.
void write_world(const std::filesystem::path& dir, const world::World& world);

/// Reads a world folder (or its world.yaml). Throws IoError / ConfigError with file:line.
world::World read_world(const std::filesystem::path& path);

/// A world from a ROS map_server YAML (+ its PGM/PNG) via world_from_occupancy; the name is
/// the YAML's folder name. No tags, no slip zones (see world/placement.hpp).
world::World world_from_map_file(const std::filesystem::path& map_yaml,
                                 const world::FromMapOptions& options = {});

/// Either kind: a world folder / world.yaml, or any other YAML as a ROS map.
world::World load_world(const std::filesystem::path& path,
                        const world::FromMapOptions& options = {});

/// True when `path` is a world folder or a world.yaml (has "format: rfidslam-world").
bool is_world_file(const std::filesystem::path& path);

}  // namespace rfidslam::io
