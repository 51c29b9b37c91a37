// A self-contained HTML replay of a team exploration run: a canvas with the explored cells,
// the robots' paths, dropped tags and found victims up to the time of a slider (plain
// JavaScript, no external files).
#pragma once

#include <string>

#include "rfidslam/explore/team_exploration.hpp"

namespace rfidslam::explore {

/// The HTML page (UTF-8) for `result`, titled `title`.
std::string replay_html(const ExplorationResult& result, const std::string& title);

}  // namespace rfidslam::explore
