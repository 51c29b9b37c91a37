// V_r / F_o bookkeeping and Kleiner's Algorithms 1 and 2.
#include "rfidslam/explore/tag_memory.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "rfidslam/core/errors.hpp"

namespace rfidslam::explore {

void TagMemoryConfig::validate() const {
  std::string bad;
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) bad += " resolution_m";
  if (!(epsilon_m >= resolution_m) || !std::isfinite(epsilon_m)) bad += " epsilon_m";
  if (!bad.empty()) throw ConfigError("TagMemoryConfig: invalid" + bad);
}

RobotMemory::RobotMemory(RobotId self, const MapLimits& area, const TagMemoryConfig& config)
    : self_(self), config_(config) {
  config_.validate();
  const double q = config_.resolution_m;
  const MapLimits buckets(q, area.origin_m(), static_cast<int>(std::ceil(area.width_m() / q)),
                          static_cast<int>(std::ceil(area.height_m() / q)));
  visited_ = GridMap<std::vector<Stamp>>(buckets, {});
  frontiers_ = GridMap<std::uint8_t>(buckets, 0);
  written_ = GridMap<std::uint8_t>(buckets, 0);
}

void RobotMemory::add_visited(const Vec2& position, double t_s, RobotId robot) {
  const CellIndex b = visited_.limits().cell_of(position);
  if (!visited_.limits().contains(b) || !std::isfinite(t_s)) return;
  std::vector<Stamp>& stamps = visited_.at(b);
  for (Stamp& s : stamps) {
    if (s.robot == robot) {
      s.t_s = std::max(s.t_s, t_s);
      return;
    }
  }
  stamps.push_back({robot, t_s});
  ++visited_count_;
}

void RobotMemory::add_other_frontier(const Vec2& position) {
  const CellIndex b = frontiers_.limits().cell_of(position);
  if (!frontiers_.limits().contains(b) || frontiers_.at(b) != 0) return;
  frontiers_.at(b) = 1;
  frontier_buckets_.push_back(b);
  ++frontier_count_;
}

void RobotMemory::add_written_frontier(const Vec2& position) {
  const CellIndex b = written_.limits().cell_of(position);
  if (written_.limits().contains(b)) written_.at(b) = 1;
}

bool RobotMemory::wrote_frontier(const Vec2& position) const {
  const CellIndex b = written_.limits().cell_of(position);
  return written_.limits().contains(b) && written_.at(b) != 0;
}

void RobotMemory::remove_other_frontiers_if(const std::function<bool(const Vec2&)>& closed) {
  std::erase_if(frontier_buckets_, [&](const CellIndex& b) {
    if (!closed(frontiers_.limits().center_of(b))) return false;
    frontiers_.at(b) = 0;
    --frontier_count_;
    return true;
  });
}

bool RobotMemory::self_visited(const Vec2& position, double t_s) const {
  const CellIndex b = visited_.limits().cell_of(position);
  if (!visited_.limits().contains(b)) return false;
  const std::vector<Stamp>& stamps = visited_.at(b);
  return std::any_of(stamps.begin(), stamps.end(),
                     [&](const Stamp& s) { return s.robot == self_ && s.t_s <= t_s; });
}

std::vector<VisitedLocation> RobotMemory::visited_within(const Vec2& center, double radius) const {
  std::vector<VisitedLocation> out;
  for_each_bucket(center, radius, [&](const CellIndex& b, const Vec2& c) {
    for (const Stamp& s : visited_.at(b)) out.push_back({c, s.t_s, s.robot});
  });
  return out;
}

std::vector<Vec2> RobotMemory::other_frontiers_within(const Vec2& center, double radius) const {
  std::vector<Vec2> out;
  for_each_bucket(center, radius, [&](const CellIndex& b, const Vec2& c) {
    if (frontiers_.at(b) != 0) out.push_back(c);
  });
  return out;
}

bool RobotMemory::near_other_frontier(const Vec2& p, double radius) const {
  if (frontier_count_ == 0) return false;
  bool found = false;
  for_each_bucket(p, radius,
                  [&](const CellIndex& b, const Vec2&) { found = found || frontiers_.at(b) != 0; });
  return found;
}

void sync_visited(RobotMemory& memory, TagContent& tag, const Vec2& tag_position) {
  for (const TagVisited& v : tag.visited) {
    memory.add_visited(tag_position + v.offset_m, v.t_s, v.robot);
  }
  tag.visited.clear();
  for (const VisitedLocation& l : memory.visited_within(tag_position, memory.config().epsilon_m)) {
    tag.visited.push_back({l.position - tag_position, l.t_s, l.robot});
  }
}

void sync_frontiers(RobotMemory& memory,
                    TagContent& tag,
                    const Vec2& tag_position,
                    const std::function<bool(const Vec2&)>& is_open,
                    const std::vector<Vec2>& own_frontiers) {
  std::erase_if(tag.frontiers, [&](const Vec2& f) {
    const Vec2 absolute = tag_position + f;
    if (!is_open(absolute)) return true;
    if (!memory.wrote_frontier(absolute)) memory.add_other_frontier(absolute);
    return false;
  });
  // One F_tag entry per memory bucket: the memory grid is the tag's resolution.
  const double eps = memory.config().epsilon_m;
  std::vector<CellIndex> taken;
  for (const Vec2& f : tag.frontiers) taken.push_back(memory.bucket_of(tag_position + f));
  auto add = [&](const Vec2& absolute) {
    const Vec2 offset = absolute - tag_position;
    if (offset.norm() >= eps) return false;
    const CellIndex b = memory.bucket_of(absolute);
    if (std::find(taken.begin(), taken.end(), b) != taken.end()) return false;
    taken.push_back(b);
    tag.frontiers.push_back(offset);
    return true;
  };
  // The robot notes where its own cells will be read back: the tag stores offsets on a grid of
  // resolution q around itself (tag_codec), so a cell comes back snapped to that grid.
  const double q = memory.config().resolution_m;
  for (const Vec2& f : own_frontiers) {
    if (!add(f)) continue;
    const Vec2 offset = f - tag_position;
    memory.add_written_frontier(tag_position +
                                q * Vec2(std::round(offset.x() / q), std::round(offset.y() / q)));
    memory.add_written_frontier(f);
  }
  for (const Vec2& f : memory.other_frontiers_within(tag_position, eps)) add(f);
}

}  // namespace rfidslam::explore
