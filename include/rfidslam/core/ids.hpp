// Typed identifiers, so that a tag id cannot be passed where a robot id goes.
#pragma once

#include <compare>
#include <cstdint>
#include <functional>

namespace rfidslam {

/// Unique id of an RFID tag (HF: low bits of the 64-bit UID; UHF: EPC index).
struct TagId {
  std::uint64_t value = 0;
  auto operator<=>(const TagId&) const = default;
};

/// Id of a robot in a team.
struct RobotId {
  std::uint32_t value = 0;
  auto operator<=>(const RobotId&) const = default;
};

/// Id of a graph vertex (g2o ids share one space for poses and points).
struct VertexId {
  std::int64_t value = 0;
  auto operator<=>(const VertexId&) const = default;
};

}  // namespace rfidslam

template <>
struct std::hash<rfidslam::TagId> {
  std::size_t operator()(const rfidslam::TagId& id) const noexcept {
    return std::hash<std::uint64_t>{}(id.value);
  }
};
template <>
struct std::hash<rfidslam::RobotId> {
  std::size_t operator()(const rfidslam::RobotId& id) const noexcept {
    return std::hash<std::uint32_t>{}(id.value);
  }
};
template <>
struct std::hash<rfidslam::VertexId> {
  std::size_t operator()(const rfidslam::VertexId& id) const noexcept {
    return std::hash<std::int64_t>{}(id.value);
  }
};
