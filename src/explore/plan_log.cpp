// The plan log's CSV form.
#include "rfidslam/explore/plan_log.hpp"

#include <cstdio>

namespace rfidslam::explore {
namespace {

std::string number(const char* format, double value) {
  char text[48];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

/// ",x,y" of a position [m] (0.1 mm).
std::string position(const Vec2& p) {
  return "," + number("%.4f", p.x()) + "," + number("%.4f", p.y());
}

/// The utility terms, travel cost and score of a scored frontier, each after a comma.
std::string terms(const ScoredFrontier& f) {
  return "," + number("%.0f", f.k) + "," + number("%.6f", f.penalty) + "," +
         number("%.6f", f.k - f.penalty) + "," + number("%.4f", f.cost_m) + "," +
         number("%.6f", f.score);
}

std::string record_line(const PlanRecord& r) {
  std::string line = number("%.1f", r.t_s) + "," + std::to_string(r.robot.value) +
                     position(r.position_m) + "," + std::string(to_string(r.reason)) + "," +
                     std::to_string(r.report.reachable);
  const std::optional<ScoredFrontier>& chosen = r.report.chosen;
  if (chosen) {
    line += position(chosen->position_m) + (chosen->inflated ? ",1" : ",0");
    line += terms(*chosen) + "," + std::to_string(r.report.cluster_cells);
  } else {
    line += ",,,,,,,,,";
  }
  const std::optional<ScoredFrontier>& runner_up = r.report.runner_up;
  line += runner_up ? position(runner_up->position_m) + terms(*runner_up) : ",,,,,,,";
  return line + "\n";
}

}  // namespace

std::string_view to_string(PlanReason reason) {
  switch (reason) {
    case PlanReason::kNoPlan: return "no_plan";
    case PlanReason::kIdleRetry: return "idle_retry";
    case PlanReason::kTimeout: return "timeout";
    case PlanReason::kInterval: return "interval";
    case PlanReason::kTargetSeen: return "target_seen";
    case PlanReason::kPathBlocked: return "path_blocked";
  }
  return "?";
}

const std::vector<std::string>& plan_log_columns() {
  static const std::vector<std::string> columns{
      "t_s",          "robot",        "x_m",        "y_m",           "reason",
      "reachable",    "target_x_m",   "target_y_m", "inflated",      "k",
      "penalty",      "utility",      "cost_m",     "score",         "cluster_cells",
      "runner_x_m",   "runner_y_m",   "runner_k",   "runner_penalty", "runner_utility",
      "runner_cost_m", "runner_score"};
  return columns;
}

std::string plan_log_csv(const std::vector<PlanRecord>& records) {
  std::string csv;
  for (const std::string& column : plan_log_columns()) {
    csv += (csv.empty() ? "" : ",") + column;
  }
  csv += "\n";
  for (const PlanRecord& r : records) csv += record_line(r);
  return csv;
}

}  // namespace rfidslam::explore
