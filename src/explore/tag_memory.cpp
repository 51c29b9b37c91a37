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
  if (coarse_cells < 0 || coarse_cells > kMaxCoarseCells) bad += " coarse_cells";
  // The tag stores the cell size in dm and the window's corner in cm up to 40.95 m.
  if (!(coarse_cell_m >= 0.1 && coarse_cell_m <= 25.5) ||
      std::abs(coarse_cell_m * 10.0 - std::round(coarse_cell_m * 10.0)) > 1e-6 ||
      coarse_cells * coarse_cell_m > 40.95) {
    bad += " coarse_cell_m";
  }
  if (!(coarse_max_unknown >= 0.0 && coarse_max_unknown <= 1.0)) bad += " coarse_max_unknown";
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
  if (config_.coarse_cells > 0) {
    // The lattice the robots share: multiples of the cell size from the frame's origin.
    const double c = config_.coarse_cell_m;
    const Vec2 origin(c * std::floor(area.origin_m().x() / c), c * std::floor(area.origin_m().y() / c));
    const Vec2 top = area.origin_m() + Vec2(area.width_m(), area.height_m());
    explored_ = GridMap<std::uint8_t>(
        MapLimits(c, origin, static_cast<int>(std::ceil((top.x() - origin.x()) / c)),
                  static_cast<int>(std::ceil((top.y() - origin.y()) / c))),
        0);
  }
}

void RobotMemory::add_explored(const CellIndex& lattice_cell) {
  if (!explored_.limits().contains(lattice_cell) || explored_.at(lattice_cell) != 0) return;
  explored_.at(lattice_cell) = 1;
  ++explored_count_;
}

void RobotMemory::add_written_explored(const CellIndex& lattice_cell) {
  if (explored_.limits().contains(lattice_cell) && explored_.at(lattice_cell) == 0) {
    explored_.at(lattice_cell) = 2;
  }
}

bool RobotMemory::explored_by_others(const CellIndex& lattice_cell) const {
  return explored_.limits().contains(lattice_cell) && explored_.at(lattice_cell) == 1;
}

bool RobotMemory::explored_by_others(const Vec2& p) const {
  return explored_count_ > 0 && explored_by_others(explored_.limits().cell_of(p));
}

bool RobotMemory::explored_around(const Vec2& p, double step) const {
  if (explored_count_ == 0) return false;
  for (const Vec2& q : {p, Vec2(p.x() + step, p.y()), Vec2(p.x() - step, p.y()),
                        Vec2(p.x(), p.y() + step), Vec2(p.x(), p.y() - step)}) {
    if (!explored_by_others(explored_.limits().cell_of(q))) return false;
  }
  return true;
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

namespace {

/// The lattice cells inside each explored cell of a tag's window become explored in memory (a
/// lattice cell counts as inside with a tolerance for the window's corner, stored in cm).
void read_window(RobotMemory& memory, const CoarseWindow& window, const Vec2& tag_position) {
  const MapLimits& lattice = memory.coarse_limits();
  const double tol = 0.05 * lattice.resolution_m();
  const double c = window.cell_m;
  if (window.cells <= 0 || !(c > 0.0) ||
      window.explored.size() != static_cast<std::size_t>(window.cells * window.cells)) {
    return;  // no window (a version 1 tag) or not a well-formed one
  }
  for (int y = 0; y < window.cells; ++y) {
    for (int x = 0; x < window.cells; ++x) {
      if (window.explored[static_cast<std::size_t>(y * window.cells + x)] == 0) continue;
      const Vec2 lo = tag_position + window.corner_m + c * Vec2(x, y);
      const Vec2 hi = lo + Vec2(c, c);
      const CellIndex first = lattice.cell_of(lo + Vec2(tol, tol));
      const CellIndex last = lattice.cell_of(hi - Vec2(tol, tol));
      for (int ly = first.y; ly <= last.y; ++ly) {
        for (int lx = first.x; lx <= last.x; ++lx) {
          const Vec2 cell_lo = lattice.corner_of({lx, ly});
          const Vec2 cell_hi = cell_lo + Vec2::Constant(lattice.resolution_m());
          if ((cell_lo.array() >= lo.array() - tol).all() && (cell_hi.array() <= hi.array() + tol).all()) {
            memory.add_explored({lx, ly});
          }
        }
      }
    }
  }
}

/// The window of coarse_cells x coarse_cells lattice cells around the tag's own lattice cell.
CoarseWindow write_window(RobotMemory& memory, const Vec2& tag_position,
                          const std::function<bool(const CellIndex&)>& own_explored) {
  const MapLimits& lattice = memory.coarse_limits();
  const int n = memory.config().coarse_cells;
  const CellIndex at = lattice.cell_of(tag_position);
  const CellIndex first{at.x - n / 2, at.y - n / 2};
  CoarseWindow window;
  window.cell_m = lattice.resolution_m();
  window.cells = n;
  window.corner_m = lattice.corner_of(first) - tag_position;
  window.explored.assign(static_cast<std::size_t>(n * n), 0);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const CellIndex cell{first.x + x, first.y + y};
      if (!lattice.contains(cell)) continue;
      if (memory.explored_by_others(cell)) {
        window.explored[static_cast<std::size_t>(y * n + x)] = 1;
      } else if (own_explored(cell)) {
        window.explored[static_cast<std::size_t>(y * n + x)] = 1;
        memory.add_written_explored(cell);
      }
    }
  }
  return window;
}

}  // namespace

void sync_coarse(RobotMemory& memory,
                 TagContent& tag,
                 const Vec2& tag_position,
                 const std::function<bool(const CellIndex&)>& own_explored) {
  if (!memory.has_coarse()) return;
  read_window(memory, tag.coarse, tag_position);
  tag.coarse = write_window(memory, tag_position, own_explored);
}

}  // namespace rfidslam::explore
