// Parameters of team exploration: coordination mode, the kinematic robot and its laser, the
// robot's map, target selection (Kleiner Eq. 6), tag dropping and the HF link, radio.
#pragma once

#include <string>
#include <string_view>

#include "rfidslam/explore/tag_codec.hpp"
#include "rfidslam/explore/tag_memory.hpp"
#include "rfidslam/explore/utility.hpp"

namespace rfidslam::explore {

/// How the robots of a team share what they know.
enum class Coordination {
  kNone,   ///< each robot alone
  kRfid,   ///< only through the memory of the tags they drop (Kleiner Section V)
  kFull,   ///< each robot starts with its predecessor's map (the paper's "full communication")
  kRadio,  ///< beyond the paper: maps merge whenever two robots are within radio range
};
std::string_view to_string(Coordination mode);
/// Parses "none", "rfid", "full", "radio"; throws ConfigError otherwise.
Coordination parse_coordination(std::string_view name);

struct ExploreConfig {
  // Team and run.
  int robots = 1;                     ///< team size (<= 16: robot ids fit the tag format)
  Coordination coordination = Coordination::kRfid;
  double start_interval_s = 60.0;     ///< robot i starts at i * start_interval_s [s]
  double time_limit_s = 1800.0;       ///< the run stops then [s]
  double coverage_target = 0.95;      ///< ... or when this share of the free area is explored
  double dt_s = 0.5;                  ///< simulation step = laser period [s]
  // Kinematic robot.
  double speed_m_s = 0.5;             ///< along the planned path [m/s]
  double robot_radius_m = 0.25;       ///< footprint radius, inflates obstacles for planning [m]
  /// Cost multiplier of a free map cell with occupied or bumped cells within robot_radius_m on
  /// one side (a soft inflation: paths keep off walls where there is room but still pass doors
  /// that the 0.2 m map makes look narrower than the footprint; blocking cells on opposite
  /// sides block the cell); +inf = hard inflation (session 2) [-]
  double inflated_cost = 5.0;
  // Laser (world ray casting with fewer beams than a real Hokuyo, for speed).
  double laser_range_m = 4.0;         ///< Hokuyo URG [m]
  double laser_fov_rad = 4.18879;     ///< 240 deg
  int laser_beams = 91;
  double victim_range_m = 3.0;        ///< victims seen within this range, in the FOV, in sight [m]
  // Map and target selection.
  double map_resolution_m = 0.2;      ///< cell size of each robot's occupancy grid [m]
  double map_margin_m = 1.0;          ///< the robot's grid covers the world's bounds + margin [m]
  double beta = 0.1;                  ///< Eq. 6: utility units per metre of travel [1/m]
  double replan_interval_s = 10.0;    ///< re-select the target at least this often [s]
  double min_replan_interval_s = 1.5; ///< a target seen early is replaced after this [s]
  double target_reached_m = 0.4;      ///< a target this close counts as reached [m]
  double timeout_factor = 2.0;        ///< give up after factor * planned time + slack [-]
  double timeout_slack_s = 10.0;      ///< [s]
  double blacklist_radius_m = 0.5;    ///< failed targets block frontiers this close [m]
  // Tag memory, utility, tags.
  TagMemoryConfig memory;             ///< resolution and epsilon of V_r, F_o and the tags
  UtilityConfig utility;
  int tags_per_robot = 100;           ///< magazine of the tag dropper
  double drop_spacing_m = 1.0;        ///< drop when no known tag is closer (sweeps: docs) [m]
  double drop_narrow_spacing_m = 2.0; ///< ... or this, in a narrow passage [m]
  /// Rationing: with fewer than this share of tags_per_robot left, both spacings grow by
  /// magazine_reserve * tags_per_robot / tags_left (half the magazine left: x1, a quarter: x2,
  /// the last tag: x50 with 100 tags and 0.5), so that a magazine too small for the building
  /// still leaves tags, ever sparser, in its later parts; 0 = fixed spacing until empty [-]
  double magazine_reserve = 0.5;
  double narrow_clearance_m = 0.8;    ///< walls within this on both sides = narrow passage [m]
  double tag_read_radius_m = 0.3;     ///< HF antenna under the robot reads tags this close [m]
  double tag_read_s = 0.1;            ///< reading the whole tag (2048 bit at 26 kbit/s + overhead)
  double tag_block_write_s = 0.012;   ///< writing one 32-bit block (so 64 blocks take 0.77 s)
  double tag_drop_s = 1.0;            ///< the robot stops this long to drop and write a tag [s]
  /// Diagnostic bound, not a coordination mode (kRfid with coarse maps): before each plan a
  /// robot's coarse map gets every lattice cell that another started robot's own map shows
  /// explored, as if a coarse map of the whole building reached it at once; off by default
  /// (docs/exploration.md, session 11) [-]
  bool coarse_oracle = false;
  // Radio.
  double radio_range_m = 10.0;        ///< kRadio: maps merge within this distance [m]
  double radio_period_s = 2.0;        ///< kRadio: exchange period [s]
  /// Throws ConfigError naming every bad field.
  void validate() const;
  /// The spacing factor with `tags_left` tags in the magazine (magazine_reserve) [-].
  double drop_spacing_factor(int tags_left) const;
  /// The codec settings that match `memory`.
  TagCodecConfig codec() const;
};

}  // namespace rfidslam::explore
