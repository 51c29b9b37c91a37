// The plan log of a team exploration run: every target selection with why it was made, the
// chosen frontier's utility terms and travel cost, and the best target on another frontier,
// so that a run's choices can be analysed afterwards (`rfidslam explore --plan-log FILE`).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "rfidslam/core/ids.hpp"
#include "rfidslam/core/types.hpp"
#include "rfidslam/explore/robot_explorer.hpp"

namespace rfidslam::explore {

/// Why a robot selected a target (checked in this order; the first that holds is given).
enum class PlanReason {
  kNoPlan,       ///< it had none: at the start, or the last one ended (reached, given up, bump)
  kIdleRetry,    ///< no frontier was reachable the last time; retried every re-plan interval
  kTimeout,      ///< the target took too long: given up (blacklisted)
  kInterval,     ///< the re-plan interval passed
  kTargetSeen,   ///< the target stopped being a frontier before the robot got there
  kPathBlocked,  ///< a cell on the path became blocked
};
std::string_view to_string(PlanReason reason);

/// One target selection of one robot.
struct PlanRecord {
  double t_s = 0.0;
  RobotId robot;
  Vec2 position_m = Vec2::Zero();
  PlanReason reason = PlanReason::kNoPlan;
  TargetReport report;  ///< chosen is empty when no frontier was reachable
};

/// The CSV columns, in order: t_s, robot, x_m, y_m, reason, reachable, then the chosen
/// frontier (target_x_m, target_y_m, inflated, k, penalty, utility, cost_m, score,
/// cluster_cells) and the runner-up (runner_x_m, runner_y_m, runner_k, runner_penalty,
/// runner_utility, runner_cost_m, runner_score); fields without a value are empty.
const std::vector<std::string>& plan_log_columns();

/// The records as CSV: the header line, then one line per record in the order given.
std::string plan_log_csv(const std::vector<PlanRecord>& records);

}  // namespace rfidslam::explore
