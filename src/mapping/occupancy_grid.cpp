// Log-odds occupancy grid with per-scan ray tracing.
#include "rfidslam/mapping/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "rfidslam/core/errors.hpp"

namespace rfidslam::mapping {
namespace {

/// One beam of a scan in world coordinates.
struct Beam {
  Vec2 end;
  bool hit = false;
};

/// A hit is recorded in the cell just beyond the measured range: a range ends on a surface,
/// which is often exactly a cell boundary.
constexpr double kHitNudgeM = 1e-4;

std::vector<Beam> scan_to_beams(const Pose2& T_world_laser, const LaserScan& scan,
                                const OccupancyGridConfig& config) {
  std::vector<Beam> beams;
  beams.reserve(scan.ranges_m.size());
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double range = scan.ranges_m[i];
    if (!std::isfinite(range) || range < config.min_range_m) continue;
    const double angle = scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
    const Vec2 dir(std::cos(angle), std::sin(angle));
    const bool max_range = range >= scan.range_max_m;
    if (max_range && config.max_range_clear_m <= 0.0) continue;
    const double length = max_range ? std::min(config.max_range_clear_m, scan.range_max_m)
                                    : range + kHitNudgeM;
    beams.push_back({T_world_laser.act(dir * length), !max_range});
  }
  return beams;
}

}  // namespace

void OccupancyGridConfig::validate() const {
  std::string bad;
  if (!(log_odds_hit > 0.0f)) bad += " log_odds_hit";
  if (!(log_odds_miss < 0.0f)) bad += " log_odds_miss";
  if (!(log_odds_min < 0.0f)) bad += " log_odds_min";
  if (!(log_odds_max > 0.0f)) bad += " log_odds_max";
  if (!(occupied_threshold > 0.0f && occupied_threshold < log_odds_max)) {
    bad += " occupied_threshold";
  }
  if (!(free_threshold < 0.0f && free_threshold > log_odds_min)) bad += " free_threshold";
  if (!(min_range_m >= 0.0)) bad += " min_range_m";
  if (!(max_range_clear_m >= 0.0)) bad += " max_range_clear_m";
  if (!bad.empty()) throw ConfigError("OccupancyGridConfig: invalid" + bad);
}

OccupancyGrid::OccupancyGrid(const MapLimits& limits, const OccupancyGridConfig& config)
    : config_(config), log_odds_(limits, 0.0f), last_update_(limits, 0u) {
  config_.validate();
}

CellState OccupancyGrid::classify(float value) const {
  if (value > config_.occupied_threshold) return CellState::kOccupied;
  if (value < config_.free_threshold) return CellState::kFree;
  return CellState::kUnknown;
}

CellState OccupancyGrid::state(const CellIndex& cell) const {
  if (!limits().contains(cell)) return CellState::kUnknown;
  return classify(log_odds_.at(cell));
}

std::size_t OccupancyGrid::count(CellState s) const {
  return static_cast<std::size_t>(std::count_if(
      log_odds_.data().begin(), log_odds_.data().end(),
      [&](float v) { return classify(v) == s; }));
}

bool OccupancyGrid::update(const CellIndex& cell, float delta) {
  if (!limits().contains(cell)) return false;
  std::uint32_t& last = last_update_.at(cell);
  if (last == stamp_) return false;
  last = stamp_;
  float& value = log_odds_.at(cell);
  const CellState before = classify(value);
  value = std::clamp(value + delta, config_.log_odds_min, config_.log_odds_max);
  return classify(value) != before;
}

bool OccupancyGrid::set_log_odds(const CellIndex& cell, float value) {
  if (!limits().contains(cell)) return false;
  float& current = log_odds_.at(cell);
  const CellState before = classify(current);
  current = std::clamp(value, config_.log_odds_min, config_.log_odds_max);
  return classify(current) != before;
}

std::vector<CellIndex> OccupancyGrid::insert_scan(const Pose2& T_world_laser,
                                                  const LaserScan& scan) {
  const std::vector<Beam> beams = scan_to_beams(T_world_laser, scan, config_);
  std::vector<CellIndex> changed;
  ++stamp_;
  // Hits first, so that a cell both hit and passed in the same scan counts as a hit.
  for (const Beam& beam : beams) {
    if (!beam.hit) continue;
    const CellIndex cell = limits().cell_of(beam.end);
    if (update(cell, config_.log_odds_hit)) changed.push_back(cell);
  }
  for (const Beam& beam : beams) {
    const std::vector<CellIndex> cells =
        cells_on_segment(limits(), T_world_laser.translation(), beam.end);
    const std::size_t misses = beam.hit && !cells.empty() ? cells.size() - 1 : cells.size();
    for (std::size_t i = 0; i < misses; ++i) {
      if (!beam.hit && config_.no_return_stops_at_occupied &&
          state(cells[i]) == CellState::kOccupied) {
        break;
      }
      if (update(cells[i], config_.log_odds_miss)) changed.push_back(cells[i]);
    }
  }
  return changed;
}

void OccupancyGrid::insert_ray(const Vec2& origin, const Vec2& end, bool hit,
                               std::vector<CellIndex>& changed) {
  ++stamp_;
  const std::vector<CellIndex> cells = cells_on_segment(limits(), origin, end);
  if (cells.empty()) return;
  const std::size_t misses = hit ? cells.size() - 1 : cells.size();
  if (hit && update(cells.back(), config_.log_odds_hit)) changed.push_back(cells.back());
  for (std::size_t i = 0; i < misses; ++i) {
    if (update(cells[i], config_.log_odds_miss)) changed.push_back(cells[i]);
  }
}

GridMap<std::int8_t> OccupancyGrid::to_ros() const {
  GridMap<std::int8_t> ros(limits(), static_cast<std::int8_t>(-1));
  for (std::size_t i = 0; i < log_odds_.data().size(); ++i) {
    const float value = log_odds_.data()[i];
    if (classify(value) == CellState::kUnknown) continue;
    const double p = 1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(value)));
    ros.data()[i] = static_cast<std::int8_t>(std::lround(100.0 * p));
  }
  return ros;
}

std::vector<CellIndex> cells_on_segment(const MapLimits& limits, const Vec2& a, const Vec2& b) {
  const double res = limits.resolution_m();
  const Vec2 start = (a - limits.origin_m()) / res;  // in cell units
  const Vec2 end = (b - limits.origin_m()) / res;
  CellIndex cell{static_cast<int>(std::floor(start.x())), static_cast<int>(std::floor(start.y()))};
  const CellIndex last{static_cast<int>(std::floor(end.x())), static_cast<int>(std::floor(end.y()))};
  const Vec2 d = end - start;
  const int step_x = d.x() > 0 ? 1 : -1;
  const int step_y = d.y() > 0 ? 1 : -1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Parameter t in [0, 1] along the segment at which the next x / y cell boundary is crossed.
  const double delta_x = d.x() != 0.0 ? std::abs(1.0 / d.x()) : kInf;
  const double delta_y = d.y() != 0.0 ? std::abs(1.0 / d.y()) : kInf;
  double next_x = d.x() != 0.0
                      ? (step_x > 0 ? (cell.x + 1 - start.x()) : (start.x() - cell.x)) * delta_x
                      : kInf;
  double next_y = d.y() != 0.0
                      ? (step_y > 0 ? (cell.y + 1 - start.y()) : (start.y() - cell.y)) * delta_y
                      : kInf;
  const int steps = std::abs(last.x - cell.x) + std::abs(last.y - cell.y);
  std::vector<CellIndex> cells;
  cells.reserve(static_cast<std::size_t>(steps) + 1);
  cells.push_back(cell);
  for (int i = 0; i < steps; ++i) {
    // Never step past the last cell along an axis (guards against rounding at corners).
    const bool x_done = cell.x == last.x;
    const bool y_done = cell.y == last.y;
    if (!x_done && (y_done || next_x < next_y)) {
      cell.x += step_x;
      next_x += delta_x;
    } else {
      cell.y += step_y;
      next_y += delta_y;
    }
    cells.push_back(cell);
  }
  return cells;
}

}  // namespace rfidslam::mapping
