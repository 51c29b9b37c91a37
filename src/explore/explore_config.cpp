// Validation and names of the exploration parameters.
#include "rfidslam/explore/explore_config.hpp"

#include <cmath>
#include <string>

#include "rfidslam/core/errors.hpp"

namespace rfidslam::explore {

std::string_view to_string(Coordination mode) {
  switch (mode) {
    case Coordination::kNone: return "none";
    case Coordination::kRfid: return "rfid";
    case Coordination::kFull: return "full";
    case Coordination::kRadio: return "radio";
  }
  return "unknown";
}

Coordination parse_coordination(std::string_view name) {
  for (const Coordination mode : {Coordination::kNone, Coordination::kRfid, Coordination::kFull,
                                  Coordination::kRadio}) {
    if (name == to_string(mode)) return mode;
  }
  throw ConfigError("coordination: unknown mode '" + std::string(name) +
                    "' (expected none, rfid, full or radio)");
}

void ExploreConfig::validate() const {
  std::string bad;
  auto positive = [&](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) bad += std::string(" ") + name;
  };
  auto non_negative = [&](double v, const char* name) {
    if (!(v >= 0.0) || !std::isfinite(v)) bad += std::string(" ") + name;
  };
  if (robots < 1 || robots > 16) bad += " robots";
  non_negative(start_interval_s, "start_interval_s");
  positive(time_limit_s, "time_limit_s");
  if (!(coverage_target > 0.0 && coverage_target <= 1.0)) bad += " coverage_target";
  positive(dt_s, "dt_s");
  positive(speed_m_s, "speed_m_s");
  positive(robot_radius_m, "robot_radius_m");
  if (!(inflated_cost >= 1.0)) bad += " inflated_cost";
  positive(laser_range_m, "laser_range_m");
  if (!(laser_fov_rad > 0.0 && laser_fov_rad <= 2.0 * 3.14159265358979323846)) bad += " laser_fov_rad";
  if (laser_beams < 2) bad += " laser_beams";
  non_negative(victim_range_m, "victim_range_m");
  positive(map_resolution_m, "map_resolution_m");
  non_negative(map_margin_m, "map_margin_m");
  non_negative(beta, "beta");
  positive(replan_interval_s, "replan_interval_s");
  non_negative(min_replan_interval_s, "min_replan_interval_s");
  positive(target_reached_m, "target_reached_m");
  if (!(timeout_factor >= 1.0)) bad += " timeout_factor";
  non_negative(timeout_slack_s, "timeout_slack_s");
  non_negative(blacklist_radius_m, "blacklist_radius_m");
  if (tags_per_robot < 0) bad += " tags_per_robot";
  positive(drop_spacing_m, "drop_spacing_m");
  positive(drop_narrow_spacing_m, "drop_narrow_spacing_m");
  if (!(magazine_reserve >= 0.0 && magazine_reserve <= 1.0)) bad += " magazine_reserve";
  non_negative(narrow_clearance_m, "narrow_clearance_m");
  positive(tag_read_radius_m, "tag_read_radius_m");
  non_negative(tag_read_s, "tag_read_s");
  positive(tag_block_write_s, "tag_block_write_s");
  non_negative(tag_drop_s, "tag_drop_s");
  non_negative(radio_range_m, "radio_range_m");
  positive(radio_period_s, "radio_period_s");
  if (!bad.empty()) throw ConfigError("ExploreConfig: invalid" + bad);
  memory.validate();
  utility.validate();
  codec().validate();
}

double ExploreConfig::drop_spacing_factor(int tags_left) const {
  const double reserve = magazine_reserve * tags_per_robot;
  if (tags_left <= 0 || tags_left >= reserve) return 1.0;
  return reserve / tags_left;
}

TagCodecConfig ExploreConfig::codec() const {
  return TagCodecConfig{.resolution_m = memory.resolution_m, .epsilon_m = memory.epsilon_m};
}

}  // namespace rfidslam::explore
