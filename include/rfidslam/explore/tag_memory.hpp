// Kleiner's tag memory (IROS 2006, Section V): each robot's visited locations V_r (time-stamped,
// including its planned path) and the frontier cells F_o it learnt from other robots; a tag's
// content V_tag / F_tag as locations relative to the tag within radius epsilon; Algorithm 1
// (synchronise V_r and V_tag) and Algorithm 2 (synchronise F_r and F_tag). Beyond the paper
// (layout version 2): a coarse explored / not explored map around the tag, merged on every pass
// as Algorithm 1 merges V (sync_coarse).
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <vector>

#include "rfidslam/core/grid_map.hpp"
#include "rfidslam/core/ids.hpp"
#include "rfidslam/core/types.hpp"

namespace rfidslam::explore {

/// Resolution and radius of the locations that robots remember and tags carry.
struct TagMemoryConfig {
  double resolution_m = 0.5;  ///< locations are kept on a grid of this cell size [m]
  double epsilon_m = 5.0;     ///< a tag carries locations within this distance of itself [m]
  /// Coarse map (tag layout version 2): each tag carries coarse_cells x coarse_cells cells of
  /// coarse_cell_m around itself, one bit each (explored or not); 0 = none (version 1 tags).
  /// 12 x 2 m (24 m, 184 bits with its header): docs/exploration.md, session 10.
  int coarse_cells = 12;
  double coarse_cell_m = 2.0;  ///< a multiple of 0.1 m, 0.1 .. 25.5 [m]
  /// A robot's own map counts a coarse cell explored with known free space, no frontier cell
  /// and at most this share of its map cells unknown (walls split cells: a room behind the wall
  /// of a mapped corridor is not explored) [-]
  double coarse_max_unknown = 0.25;
  void validate() const;      ///< throws ConfigError naming the bad fields
};

/// Largest coarse window side [cells] (1024 bits).
inline constexpr int kMaxCoarseCells = 32;

/// A tag's coarse map: cells of cell_m on the lattice the robots share (multiples of cell_m
/// from their common frame's origin), `cells` x `cells` of them from the lower-left corner
/// `corner_m` (relative to the tag; the tag lies inside the window). explored[y * cells + x]:
/// 1 = a writer's map, or what it had read on other tags, showed known free space there and
/// no frontier cell (nothing left to explore in the cell).
struct CoarseWindow {
  double cell_m = 0.0;
  int cells = 0;  ///< 0 = no window
  Vec2 corner_m = Vec2::Zero();
  std::vector<std::uint8_t> explored;
  bool operator==(const CoarseWindow&) const = default;
};

/// One visited (or planned) location l_i of V_r: absolute position and time stamp. A planned
/// location carries the time the robot expects to get there (in the future when added).
struct VisitedLocation {
  Vec2 position = Vec2::Zero();
  double t_s = 0.0;
  RobotId robot;  ///< who was (or plans to be) there
};

/// A visited location on a tag, relative to the tag.
struct TagVisited {
  Vec2 offset_m = Vec2::Zero();
  double t_s = 0.0;
  RobotId robot;
  bool operator==(const TagVisited&) const = default;
};

/// What a tag holds: V_tag and F_tag relative to the tag, who wrote it last and when.
struct TagContent {
  RobotId writer;
  std::uint8_t sequence = 0;  ///< incremented by every write (wraps)
  double t_s = 0.0;           ///< time of the write [s]
  std::vector<TagVisited> visited;
  std::vector<Vec2> frontiers;  ///< F_tag: frontier cells relative to the tag [m]
  CoarseWindow coarse;          ///< layout version 2 only
};

/// A robot's V_r and F_o, bucketed on a grid of TagMemoryConfig::resolution_m cells over the
/// area: per bucket and robot only the latest time stamp is kept, so V_r stays bounded.
class RobotMemory {
 public:
  RobotMemory() = default;
  /// `area` bounds the locations kept (others are ignored). Throws ConfigError.
  RobotMemory(RobotId self, const MapLimits& area, const TagMemoryConfig& config);

  RobotId self() const { return self_; }
  const TagMemoryConfig& config() const { return config_; }

  /// Adds (or refreshes) a location of V_r; keeps the later time stamp per bucket and robot.
  void add_visited(const Vec2& position, double t_s, RobotId robot);
  /// Adds a frontier cell of another robot to F_o.
  void add_other_frontier(const Vec2& position);
  /// Notes that this robot wrote one of its own frontier cells at `position` on a tag: F_tag
  /// entries there are its own, read back, not frontiers of other robots (Kleiner's F_o).
  void add_written_frontier(const Vec2& position);
  /// True when this robot wrote an own frontier cell in the bucket of `position`.
  bool wrote_frontier(const Vec2& position) const;
  /// Removes the F_o cells for which `closed` is true (explored by this robot meanwhile).
  void remove_other_frontiers_if(const std::function<bool(const Vec2&)>& closed);

  /// V_r entries within `radius` of `center` (bucket centres as positions).
  std::vector<VisitedLocation> visited_within(const Vec2& center, double radius) const;
  /// F_o cells within `radius` of `center`.
  std::vector<Vec2> other_frontiers_within(const Vec2& center, double radius) const;
  /// True when an F_o cell lies within `radius` of p.
  bool near_other_frontier(const Vec2& p, double radius) const;
  /// Calls fn for each V_r entry of another robot within `radius` of p (for the utility; a
  /// template, as it runs for every frontier the target search settles).
  template <typename Fn>
  void for_each_other_visited(const Vec2& p, double radius, Fn&& fn) const {
    for_each_bucket(p, radius, [&](const CellIndex& b, const Vec2& c) {
      for (const Stamp& s : visited_.at(b)) {
        if (s.robot != self_) fn(VisitedLocation{c, s.t_s, s.robot});
      }
    });
  }

  /// True when this robot itself was in the bucket of `position` at or before t_s (its own
  /// V_r entry there; per bucket only the latest stamp is kept, so a later planned pass hides
  /// an earlier visit).
  bool self_visited(const Vec2& position, double t_s) const;

  /// The memory bucket of a position (one tag entry per bucket).
  CellIndex bucket_of(const Vec2& position) const { return visited_.limits().cell_of(position); }

  std::size_t visited_count() const { return visited_count_; }
  std::size_t other_frontier_count() const { return frontier_count_; }

  /// The coarse lattice (cells of coarse_cell_m aligned to the frame's origin, covering the
  /// area); empty when config().coarse_cells is 0.
  const MapLimits& coarse_limits() const { return explored_.limits(); }
  bool has_coarse() const { return config_.coarse_cells > 0; }
  /// Marks the lattice cell as explored by another robot (read on a tag), unless this robot
  /// wrote it explored from its own map (its own cell read back, as wrote_frontier).
  void add_explored(const CellIndex& lattice_cell);
  /// Notes that this robot wrote the lattice cell explored from its own map.
  void add_written_explored(const CellIndex& lattice_cell);
  /// True when the lattice cell of p was read as explored on a tag.
  bool explored_by_others(const Vec2& p) const;
  bool explored_by_others(const CellIndex& lattice_cell) const;
  /// True when the lattice cells of p and of p +- step along x and y were all read as explored:
  /// what lies around p (a frontier cell and its neighbours `step` away) is known to others.
  bool explored_around(const Vec2& p, double step) const;
  std::size_t explored_count() const { return explored_count_; }

 private:
  struct Stamp {
    RobotId robot;
    double t_s = 0.0;
  };
  /// Calls fn(bucket, bucket centre) for each bucket whose centre lies within `radius`.
  template <typename Fn>
  void for_each_bucket(const Vec2& center, double radius, Fn&& fn) const {
    const MapLimits& limits = visited_.limits();
    const CellIndex lo = limits.cell_of(center - Vec2(radius, radius));
    const CellIndex hi = limits.cell_of(center + Vec2(radius, radius));
    for (int y = std::max(lo.y, 0); y <= std::min(hi.y, limits.height() - 1); ++y) {
      for (int x = std::max(lo.x, 0); x <= std::min(hi.x, limits.width() - 1); ++x) {
        const Vec2 c = limits.center_of({x, y});
        if ((c - center).norm() < radius) fn(CellIndex{x, y}, c);
      }
    }
  }

  RobotId self_;
  TagMemoryConfig config_;
  GridMap<std::vector<Stamp>> visited_;
  GridMap<std::uint8_t> frontiers_;  ///< 1 = an F_o cell lies in this bucket
  GridMap<std::uint8_t> written_;    ///< 1 = this robot wrote an own frontier cell of this bucket
  std::vector<CellIndex> frontier_buckets_;
  std::size_t visited_count_ = 0;
  std::size_t frontier_count_ = 0;
  GridMap<std::uint8_t> explored_;  ///< coarse lattice: 1 = explored by others (from tags),
                                    ///< 2 = written explored by this robot from its own map
  std::size_t explored_count_ = 0;
};

/// Algorithm 1: adds every location of V_tag (made absolute with the tag's position) to V_r,
/// then replaces V_tag by the locations of V_r within epsilon of the tag (made relative).
void sync_visited(RobotMemory& memory, TagContent& tag, const Vec2& tag_position);

/// Algorithm 2: each F_tag cell still open (`is_open`: not yet explored by this robot) is kept
/// and, unless this robot wrote it itself (its own frontier read back), added to F_o; the others
/// are removed from F_tag; then this robot's frontier cells and its F_o cells within epsilon of
/// the tag are added to F_tag (one per memory bucket).
void sync_frontiers(RobotMemory& memory,
                    TagContent& tag,
                    const Vec2& tag_position,
                    const std::function<bool(const Vec2&)>& is_open,
                    const std::vector<Vec2>& own_frontiers);

/// Algorithm 1's counterpart for the coarse map (layout version 2): every cell of the tag's
/// window marked explored is added to the robot's explored lattice cells (the lattice cells that
/// lie inside it, unless the robot wrote them explored itself: its own cells read back); then
/// the window is replaced by the coarse_cells x coarse_cells lattice cells around the tag's own,
/// each explored when the robot read so on a tag or `own_explored` (its
/// own map) says so, so that a tag keeps what every writer knew (an OR, as V_tag keeps every
/// writer's visits). Nothing happens when the memory has no coarse map.
void sync_coarse(RobotMemory& memory,
                 TagContent& tag,
                 const Vec2& tag_position,
                 const std::function<bool(const CellIndex&)>& own_explored);

}  // namespace rfidslam::explore
