// The team exploration loop: activation, sensing, planning, kinematic motion, tags, radio.
#include "rfidslam/explore/team_exploration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "rfidslam/core/angle.hpp"
#include "rfidslam/core/random.hpp"
#include "rfidslam/explore/robot_explorer.hpp"
#include "rfidslam/world/queries.hpp"
#include "rfidslam/world/ray_cast.hpp"

namespace rfidslam::explore {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kCoverageSampleS = 10.0;
/// Start cells keep this much more than the robot radius to the nearest non-free cell [m].
constexpr double kStartClearanceM = 0.15;
/// A robot with a plan that has not got this far from where it stood kStuckS ago is stuck [m].
constexpr double kProgressM = 0.5;
constexpr double kStuckS = 30.0;
/// How far an escape drives back along the robot's own trail [m]; the trail keeps a bit more.
constexpr double kEscapeM = 0.6;
constexpr double kTrailM = 1.5;

struct Tag {
  DroppedTag info;
  TagImage image{};
};

/// A piece of straight motion during one step.
struct Segment {
  Vec2 a;
  Vec2 b;
};

struct RobotState {
  RobotExplorer explorer;
  RobotTrack track;
  Pose2 pose;
  bool active = false;
  bool idle = false;
  std::optional<Plan> plan;
  bool escaping = false;       ///< the plan drives back along the trail (not to a frontier)
  std::size_t next_waypoint = 0;
  // Timers of the robot's own decisions; they stand still while it stops to drop a tag, so
  // that a drop delays what the robot does but does not change it.
  double plan_time = -kInf;
  double deadline = kInf;
  Vec2 anchor = Vec2::Zero();  ///< where the robot stood at anchor_time (progress watchdog)
  double anchor_time = 0.0;
  double busy_until = -kInf;
  std::vector<Vec2> trail;     ///< ends of the robot's last straight moves, newest last
  int tags_left = 0;
  std::vector<std::size_t> known_tags;
  std::vector<std::size_t> inside;     ///< tags within read range after the last step
  std::vector<std::size_t> radio_cursor;  ///< per other robot: its change log consumed so far
};

double distance_to_segment(const Vec2& p, const Segment& s) {
  const Vec2 d = s.b - s.a;
  const double len2 = d.squaredNorm();
  const double u = len2 > 0.0 ? std::clamp((p - s.a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (s.a + u * d - p).norm();
}

/// True when a tag's V_tag holds visits of a robot other than `self`.
bool visits_of_others(const TagContent& content, RobotId self) {
  return std::any_of(content.visited.begin(), content.visited.end(),
                     [&](const TagVisited& v) { return v.robot != self; });
}

MapLimits robot_map_limits(const world::World& world, const ExploreConfig& config) {
  const MapLimits& w = world.materials.limits();
  const double res = config.map_resolution_m;
  const double m = config.map_margin_m;
  return MapLimits(res, w.origin_m() - Vec2(m, m),
                   static_cast<int>(std::ceil((w.width_m() + 2.0 * m) / res)),
                   static_cast<int>(std::ceil((w.height_m() + 2.0 * m) / res)));
}

std::vector<Pose2> draw_starts(const ExplorationSite& site,
                               const ExploreConfig& config,
                               std::uint64_t seed) {
  Rng rng = make_rng(seed, "explore.starts");
  std::uniform_int_distribution<std::size_t> pick(0, site.start_positions.size() - 1);
  std::uniform_real_distribution<double> yaw(-kPi, kPi);
  std::vector<Pose2> starts;
  for (int r = 0; r < config.robots; ++r) {
    const Vec2 p = site.start_positions[pick(rng)];
    starts.emplace_back(p, yaw(rng));
  }
  return starts;
}

class TeamRun {
 public:
  TeamRun(const world::World& world,
          const ExplorationSite& site,
          const ExploreConfig& config,
          std::uint64_t seed,
          std::vector<PlanRecord>* plan_log)
      : world_(world),
        config_(config),
        plan_log_(plan_log),
        limits_(site.limits),
        explorable_(site.explorable),
        observed_(limits_, 0u) {
    config_.validate();
    if (site.robot_radius_m != config.robot_radius_m ||
        site.map_resolution_m != config.map_resolution_m ||
        site.map_margin_m != config.map_margin_m) {
      throw std::invalid_argument("explore: the site was made for another footprint or map grid");
    }
    result_.first_seen_s = GridMap<float>(limits_, std::numeric_limits<float>::infinity());
    result_.free_area_m2 =
        static_cast<double>(std::count(explorable_.data().begin(), explorable_.data().end(), 1)) *
                           cell_area();
    result_.victim_count = world.victims.size();
    victim_found_.assign(world.victims.size(), false);
    const std::vector<Pose2> starts = draw_starts(site, config_, seed);
    for (int r = 0; r < config_.robots; ++r) {
      const RobotId id{static_cast<std::uint32_t>(r)};
      robots_.push_back(RobotState{RobotExplorer(id, limits_, config_), {}, starts[r]});
      RobotState& s = robots_.back();
      s.track.id = id;
      s.track.start_s = r * config_.start_interval_s;
      s.tags_left = config_.tags_per_robot;
      s.radio_cursor.assign(static_cast<std::size_t>(config_.robots), 0);
    }
  }

  ExplorationResult run() {
    double t = 0.0;
    double next_sample = 0.0;
    for (; t <= config_.time_limit_s; t += config_.dt_s) {
      activate_robots(t);
      for (RobotState& robot : robots_) {
        if (robot.active) step(robot, t);
      }
      if (config_.coordination == Coordination::kRadio) exchange_by_radio(t);
      if (t >= next_sample) {
        result_.coverage_over_time.push_back({t, result_.explored_m2});
        next_sample += kCoverageSampleS;
      }
      if (result_.explored_m2 >= config_.coverage_target * result_.free_area_m2) {
        result_.coverage_reached = true;
        break;
      }
      if (all_started(t) &&
          std::all_of(robots_.begin(), robots_.end(), [](const RobotState& r) { return r.idle; })) {
        break;  // nobody can reach a frontier any more, and nothing will change that
      }
    }
    return finish(std::min(t, config_.time_limit_s));
  }

 private:
  double cell_area() const { return limits_.resolution_m() * limits_.resolution_m(); }
  bool rfid() const { return config_.coordination == Coordination::kRfid; }

  bool all_started(double t) const { return t >= (config_.robots - 1) * config_.start_interval_s; }

  void activate_robots(double t) {
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      RobotState& robot = robots_[i];
      if (robot.active || t < robot.track.start_s) continue;
      robot.active = true;
      robot.anchor = robot.pose.translation();
      robot.anchor_time = t;
      robot.trail = {robot.anchor};
      if (config_.coordination == Coordination::kFull && i > 0) {
        robot.explorer.merge_map(robots_[i - 1].explorer.map());
        robot.track.first_news_s = t;
      }
      // Look around once: the laser covers 240 deg, so scan forward and backward.
      sense(robot, t);
      robot.pose = Pose2(robot.pose.translation(), robot.pose.yaw() + kPi);
      sense(robot, t);
    }
  }

  LaserScan simulate_scan(const Pose2& pose, double t) const {
    LaserScan scan;
    scan.t_s = t;
    scan.angle_min_rad = -0.5 * config_.laser_fov_rad;
    scan.angle_increment_rad = config_.laser_fov_rad / (config_.laser_beams - 1);
    scan.range_max_m = config_.laser_range_m;
    scan.ranges_m.reserve(static_cast<std::size_t>(config_.laser_beams));
    for (int i = 0; i < config_.laser_beams; ++i) {
      const double angle = pose.yaw() + scan.angle_min_rad + i * scan.angle_increment_rad;
      const world::RayHit hit =
          world::cast_ray(world_, pose.translation(), angle, config_.laser_range_m);
      scan.ranges_m.push_back(static_cast<float>(hit.hit ? hit.range_m : config_.laser_range_m));
    }
    return scan;
  }

  void sense(RobotState& robot, double t) {
    const std::vector<CellIndex> changed =
        robot.explorer.insert_scan(robot.pose, simulate_scan(robot.pose, t));
    const std::uint32_t bit = 1u << robot.track.id.value;
    for (const CellIndex& c : changed) {
      if (!robot.explorer.map().is_known(c) || explorable_.at(c) == 0) continue;
      std::uint32_t& seen = observed_.at(c);
      if (seen & bit) continue;
      seen |= bit;
      robot.track.seen_m2 += cell_area();
      float& first = result_.first_seen_s.at(c);
      if (std::isfinite(first)) continue;
      first = static_cast<float>(t);
      result_.explored_m2 += cell_area();
      robot.track.explored_m2 += cell_area();
    }
    find_victims(robot, t);
  }

  void find_victims(RobotState& robot, double t) {
    for (std::size_t v = 0; v < world_.victims.size(); ++v) {
      if (victim_found_[v]) continue;
      const Vec2 d = world_.victims[v].position - robot.pose.translation();
      const double range = d.norm();
      if (range > config_.victim_range_m) continue;
      const double bearing = std::atan2(d.y(), d.x());
      if (std::abs(wrap_angle(bearing - robot.pose.yaw())) > 0.5 * config_.laser_fov_rad) continue;
      const world::RayHit hit = world::cast_ray(world_, robot.pose.translation(), bearing, range);
      if (hit.hit && hit.range_m < range - limits_.resolution_m()) continue;  // out of sight
      victim_found_[v] = true;
      result_.victims_found.push_back(
          {world_.victims[v].id, world_.victims[v].position, robot.track.id, t});
    }
  }

  void step(RobotState& robot, double t) {
    robot.track.path.push_back({t, robot.pose});
    if (t < robot.busy_until) {  // dropping a tag: the robot's timers stand still
      robot.plan_time += config_.dt_s;
      robot.deadline += config_.dt_s;
      robot.anchor_time += config_.dt_s;
      return;
    }
    plan_if_needed(robot, t);
    if (robot.idle) {
      robot.track.idle_s += config_.dt_s;
      robot.anchor_time = t;
      return;
    }
    watch_progress(robot, t);
    const std::vector<Segment> moved = move(robot);
    sense(robot, t);
    if (robot.plan && !robot.escaping &&
        (robot.plan->target_m - robot.pose.translation()).norm() <= config_.target_reached_m) {
      reach_target(robot, t);
    }
    if (rfid()) {
      pass_tags(robot, moved, t);
      drop_tag_if_needed(robot, t);
    }
    if (rfid()) robot.explorer.memory().add_visited(robot.pose.translation(), t, robot.track.id);
  }

  /// No robot stays stuck: one that has not moved kProgressM in kStuckS (bumping, oscillating
  /// between plans) gives its target up and backs off along its trail.
  void watch_progress(RobotState& robot, double t) {
    if ((robot.pose.translation() - robot.anchor).norm() > kProgressM) {
      robot.anchor = robot.pose.translation();
      robot.anchor_time = t;
      return;
    }
    if (t - robot.anchor_time < kStuckS) return;
    ++robot.track.stuck;
    if (robot.plan && !robot.escaping) give_up(robot);
    escape(robot);
    robot.anchor_time = t;
  }

  /// Drives back along the robot's own trail (it came that way, so it is drivable).
  void escape(RobotState& robot) {
    Plan back;
    Vec2 p = robot.pose.translation();
    back.waypoints.push_back(p);
    double length = 0.0;
    for (auto it = robot.trail.rbegin(); it != robot.trail.rend() && length < kEscapeM; ++it) {
      length += (*it - p).norm();
      p = *it;
      back.waypoints.push_back(p);
    }
    robot.plan.reset();
    robot.escaping = false;
    if (length < 1e-6) return;  // nowhere to go back to: the next plan has to do
    back.target_m = p;
    back.target = robot.explorer.map().limits().cell_of(p);
    back.cost_m = length;
    robot.plan = std::move(back);
    robot.escaping = true;
    robot.next_waypoint = 1;
    ++robot.track.escapes;
  }

  void plan_if_needed(RobotState& robot, double t) {
    RobotExplorer& ex = robot.explorer;
    if (robot.escaping) {
      if (robot.plan && robot.next_waypoint < robot.plan->waypoints.size()) return;
      robot.escaping = false;
      robot.plan.reset();
    }
    const std::optional<PlanReason> reason = replan_reason(robot, t);
    if (!reason || (robot.idle && t - robot.plan_time < config_.replan_interval_s)) return;
    if (rfid()) {
      ex.memory().remove_other_frontiers_if([&](const Vec2& p) { return !open_to(ex, p); });
      if (config_.coarse_oracle) share_coarse_maps(robot);
    }
    const Vec2 position = robot.pose.translation();
    if (plan_log_ == nullptr) {
      robot.plan = ex.select_target(position, t);
    } else {
      PlanRecord record{t, robot.track.id, position, *reason, {}};
      robot.plan = ex.select_target(position, t, record.report);
      plan_log_->push_back(std::move(record));
    }
    robot.plan_time = t;
    ++robot.track.plans;
    ++result_.plans;
    robot.idle = !robot.plan;
    if (!robot.plan) return;
    robot.next_waypoint = 1;
    robot.deadline = t + config_.timeout_factor * robot.plan->cost_m / config_.speed_m_s +
                     config_.timeout_slack_s;
    if (rfid()) remember_planned_path(robot, t);
  }

  /// ExploreConfig::coarse_oracle: the lattice cells that another started robot's own map shows
  /// explored become explored in this robot's coarse map.
  void share_coarse_maps(RobotState& robot) {
    RobotMemory& memory = robot.explorer.memory();
    if (!memory.has_coarse()) return;
    const MapLimits& lattice = memory.coarse_limits();
    for (int y = 0; y < lattice.height(); ++y) {
      for (int x = 0; x < lattice.width(); ++x) {
        const CellIndex cell{x, y};
        if (memory.explored_by_others(cell)) continue;
        for (const RobotState& other : robots_) {
          if (&other == &robot || !other.active) continue;
          if (other.explorer.coarse_explored(cell)) {
            memory.add_explored(cell);
            break;
          }
        }
      }
    }
  }

  /// Why the robot needs a new target now (nullopt: it keeps its plan). A target that took too
  /// long is given up here.
  std::optional<PlanReason> replan_reason(RobotState& robot, double t) {
    if (!robot.plan) return robot.idle ? PlanReason::kIdleRetry : PlanReason::kNoPlan;
    if (t > robot.deadline) {  // no progress: give this target up for good
      ++robot.track.timeouts;
      give_up(robot);
      return PlanReason::kTimeout;
    }
    if (t - robot.plan_time >= config_.replan_interval_s) return PlanReason::kInterval;
    // A target seen before it is reached is replaced, but not more often than
    // min_replan_interval_s (each plan is a Dijkstra run); a blocked path is replaced now.
    if (!robot.explorer.frontiers().contains(robot.plan->target) &&
        t - robot.plan_time >= config_.min_replan_interval_s) {
      return PlanReason::kTargetSeen;
    }
    if (robot.explorer.path_blocked(robot.plan->waypoints, robot.next_waypoint - 1)) {
      return PlanReason::kPathBlocked;
    }
    return std::nullopt;
  }

  /// The planned path goes into V_r with the expected arrival times (Kleiner: so that others
  /// avoid crossing it).
  void remember_planned_path(RobotState& robot, double t) {
    const std::vector<Vec2>& wps = robot.plan->waypoints;
    const double step = 0.5 * config_.memory.resolution_m;
    double s = 0.0;
    for (std::size_t i = 0; i + 1 < wps.size(); ++i) {
      const double len = (wps[i + 1] - wps[i]).norm();
      for (double u = 0.0; u < len; u += step) {
        const Vec2 p = wps[i] + (wps[i + 1] - wps[i]) * (u / len);
        robot.explorer.memory().add_visited(p, t + (s + u) / config_.speed_m_s, robot.track.id);
      }
      s += len;
    }
  }

  void give_up(RobotState& robot) {
    robot.explorer.blacklist(robot.plan->target_m);
    ++robot.track.blacklisted;
    robot.plan.reset();
  }

  /// Distance [m] the robot can drive from p along dir up to length before leaving free floor.
  double drivable_length(const Vec2& p, const Vec2& dir, double length) const {
    const double ds = 0.5 * world_.materials.limits().resolution_m();
    for (double s = ds; s < length + ds; s += ds) {
      const double u = std::min(s, length);
      if (!world::is_drivable(world_, p + dir * u)) return std::max(0.0, u - ds);
    }
    return length;
  }

  /// The point to mark after bumping at p while driving along dir: in front of p, in the next
  /// map cell (marking the robot's own cell would not keep the next plan from going there).
  Vec2 blocked_point(const Vec2& p, const Vec2& dir) const {
    const double ds = world_.materials.limits().resolution_m();
    const CellIndex own = limits_.cell_of(p);
    Vec2 q = p + dir * ds;
    while (limits_.cell_of(q) == own) q += dir * ds;
    return q;
  }

  std::vector<Segment> move(RobotState& robot) {
    std::vector<Segment> segments;
    if (!robot.plan) return segments;
    const std::vector<Vec2>& wps = robot.plan->waypoints;
    double budget = config_.speed_m_s * config_.dt_s;
    Vec2 p = robot.pose.translation();
    double yaw = robot.pose.yaw();
    while (budget > 1e-9 && robot.next_waypoint < wps.size()) {
      const Vec2 d = wps[robot.next_waypoint] - p;
      const double len = d.norm();
      if (len < 1e-9) {
        ++robot.next_waypoint;
        continue;
      }
      const Vec2 dir = d / len;
      yaw = std::atan2(dir.y(), dir.x());
      const double want = std::min(len, budget);
      const double got = drivable_length(p, dir, want);
      segments.push_back({p, p + dir * got});
      if (got > 0.0) robot.explorer.mark_driven(p, p + dir * got);
      p += dir * got;
      budget -= got;
      robot.track.distance_m += got;
      if (got > 0.0) extend_trail(robot, p);
      if (got < want - 1e-9) {  // bumped into something the map did not show
        ++robot.track.bumps;
        robot.pose = Pose2(p, yaw);
        const bool learnt = robot.explorer.mark_blocked(blocked_point(p, dir));
        robot.plan.reset();
        robot.escaping = false;
        // Bumping where it already knows of an obstacle (one finer than its map cells, right
        // at its own cell) teaches it nothing and the next plan would bump again: back off.
        if (!learnt) escape(robot);
        return segments;
      }
      if (got >= len - 1e-9) ++robot.next_waypoint;
    }
    robot.pose = Pose2(p, yaw);
    return segments;
  }

  void extend_trail(RobotState& robot, const Vec2& p) {
    std::vector<Vec2>& trail = robot.trail;
    trail.push_back(p);
    double length = 0.0;
    std::size_t keep = trail.size() - 1;
    while (keep > 0 && length < kTrailM) {
      length += (trail[keep] - trail[keep - 1]).norm();
      --keep;
    }
    if (keep > 0) trail.erase(trail.begin(), trail.begin() + static_cast<std::ptrdiff_t>(keep));
  }

  void reach_target(RobotState& robot, double t) {
    const Vec2 d = robot.plan->target_m - robot.pose.translation();
    if (d.norm() > 1e-6) {  // turn to face it: the laser does not see behind
      robot.pose = Pose2(robot.pose.translation(), std::atan2(d.y(), d.x()));
      sense(robot, t);
    }
    if (robot.explorer.frontiers().contains(robot.plan->target)) {
      give_up(robot);  // reached but still a frontier: cannot be explored from here
    } else {
      robot.plan.reset();
    }
  }

  void pass_tags(RobotState& robot, const std::vector<Segment>& moved, double t) {
    const double r = config_.tag_read_radius_m;
    for (std::size_t k = 0; k < tags_.size(); ++k) {
      if (std::find(robot.inside.begin(), robot.inside.end(), k) != robot.inside.end()) continue;
      for (const Segment& s : moved) {
        const double d = distance_to_segment(tags_[k].info.position, s);
        if (d >= r) continue;
        const double dwell = 2.0 * std::sqrt(r * r - d * d) / config_.speed_m_s;
        transact(robot, k, dwell, t);
        break;
      }
    }
    robot.inside.clear();
    for (std::size_t k = 0; k < tags_.size(); ++k) {
      if ((tags_[k].info.position - robot.pose.translation()).norm() < r) robot.inside.push_back(k);
    }
  }

  /// Algorithm 2's test: not yet explored by this robot, nor read as explored (coarse maps).
  bool open_to(const RobotExplorer& ex, const Vec2& p) const {
    return ex.is_open(p) && !ex.memory().explored_around(p, limits_.resolution_m());
  }

  /// Read, Algorithms 1 and 2 (and the coarse map's merge), write back (cut short when the
  /// robot leaves after dwell_s).
  void transact(RobotState& robot, std::size_t k, double dwell_s, double t) {
    Tag& tag = tags_[k];
    TagTraffic& traffic = result_.tag_traffic;
    const DecodeResult read = decode_tag(tag.image, config_.codec());
    traffic.decoded.add(read.status);
    ++traffic.transactions;
    ++robot.track.tag_reads;
    // A rejected image carries nothing trustworthy: start the tag afresh.
    TagContent content = read.status == DecodeStatus::kOk ? *read.content : TagContent{};
    const bool others_visits = visits_of_others(content, robot.track.id);
    RobotExplorer& ex = robot.explorer;
    const Vec2& at = tag.info.position;
    const std::size_t others_frontiers = ex.memory().other_frontier_count();
    sync_visited(ex.memory(), content, at);
    sync_coarse(ex.memory(), content, at,
                [&](const CellIndex& cell) { return ex.coarse_explored(cell); });
    sync_frontiers(
        ex.memory(), content, at, [&](const Vec2& p) { return open_to(ex, p); },
                   ex.frontiers_within(at, config_.memory.epsilon_m));
    if (std::isnan(robot.track.first_news_s) &&
        (others_visits || ex.memory().other_frontier_count() > others_frontiers)) {
      robot.track.first_news_s = t;
    }
    content.writer = robot.track.id;
    content.sequence = static_cast<std::uint8_t>(content.sequence + 1);
    content.t_s = t;
    const EncodeResult image = encode_tag(content, config_.codec());
    traffic.visited_dropped += image.visited_dropped;
    traffic.frontiers_dropped += image.frontiers_dropped;
    const std::size_t blocks = block_count(image.bytes);
    const double write_s = dwell_s - config_.tag_read_s;
    const std::size_t written =
        write_s <= 0.0
            ? 0
            : static_cast<std::size_t>(std::min(static_cast<double>(blocks),
                                                std::floor(write_s / config_.tag_block_write_s)));
    tag.image = partial_write(tag.image, image.bytes, written);
    if (written >= blocks) {
      ++traffic.full_writes;
    } else {
      ++traffic.partial_writes;
    }
    if (std::find(robot.known_tags.begin(), robot.known_tags.end(), k) == robot.known_tags.end()) {
      robot.known_tags.push_back(k);
    }
  }

  void drop_tag_if_needed(RobotState& robot, double t) {
    if (robot.tags_left <= 0 || t < robot.busy_until) return;
    const Vec2 p = robot.pose.translation();
    double nearest = kInf;
    for (const std::size_t k : robot.known_tags) {
      nearest = std::min(nearest, (tags_[k].info.position - p).norm());
    }
    const double c = config_.narrow_clearance_m;
    const double yaw = robot.pose.yaw();
    const bool narrow = robot.explorer.free_distance(p, yaw + 0.5 * kPi, c) < c &&
                        robot.explorer.free_distance(p, yaw - 0.5 * kPi, c) < c;
    const double factor = config_.drop_spacing_factor(robot.tags_left);  // rationing
    if (nearest < factor * config_.drop_spacing_m &&
        !(narrow && nearest >= factor * config_.drop_narrow_spacing_m)) {
      return;
    }
    const bool beside_unread = beside_unread_tag(robot, p, factor * config_.drop_spacing_m);
    const TagId id{static_cast<std::uint64_t>(tags_.size() + 1)};
    tags_.push_back(Tag{DroppedTag{id, p, robot.track.id, t}, TagImage{}});
    result_.tags.push_back(tags_.back().info);
    --robot.tags_left;
    ++robot.track.tags_dropped;
    if (beside_unread) ++robot.track.tags_beside_unread;
    transact(robot, tags_.size() - 1, kInf, t);  // the robot stands still while it writes
    robot.inside.push_back(tags_.size() - 1);
    robot.busy_until = t + config_.tag_drop_s;
  }

  /// True when a tag that `robot` never read lies within radius of p (a diagnostic: the robot
  /// cannot know it).
  bool beside_unread_tag(const RobotState& robot, const Vec2& p, double radius) const {
    for (std::size_t k = 0; k < tags_.size(); ++k) {
      if ((tags_[k].info.position - p).norm() < radius &&
          std::find(robot.known_tags.begin(), robot.known_tags.end(), k) == robot.known_tags.end()) {
        return true;
      }
    }
    return false;
  }

  void exchange_by_radio(double t) {
    if (std::fmod(t, config_.radio_period_s) >= config_.dt_s - 1e-9) return;
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      for (std::size_t j = 0; j < robots_.size(); ++j) {
        if (i == j || !robots_[i].active || !robots_[j].active) continue;
        const double d = (robots_[i].pose.translation() - robots_[j].pose.translation()).norm();
        if (d > config_.radio_range_m) continue;
        const std::vector<CellIndex>& log = robots_[j].explorer.change_log();
        std::size_t& cursor = robots_[i].radio_cursor[j];
        const std::vector<CellIndex> news(log.begin() + static_cast<std::ptrdiff_t>(cursor),
                                          log.end());
        cursor = log.size();
        if (robots_[i].explorer.merge_cells(robots_[j].explorer.map(), news) > 0 &&
            std::isnan(robots_[i].track.first_news_s)) {
          robots_[i].track.first_news_s = t;
        }
      }
    }
  }

  ExplorationResult finish(double end_s) {
    result_.end_s = end_s;
    result_.coverage_over_time.push_back({end_s, result_.explored_m2});
    result_.coverage =
        result_.free_area_m2 > 0.0 ? result_.explored_m2 / result_.free_area_m2 : 0.0;
    std::size_t seen = 0;
    std::size_t shared = 0;
    for (std::size_t i = 0; i < observed_.data().size(); ++i) {
      const std::uint32_t bits = observed_.data()[i];
      if (bits == 0 || explorable_.data()[i] == 0) continue;
      ++seen;
      if ((bits & (bits - 1)) != 0) ++shared;
    }
    result_.overlap = seen > 0 ? static_cast<double>(shared) / static_cast<double>(seen) : 0.0;
    mapping::OccupancyGrid team(limits_);
    for (RobotState& robot : robots_) {
      result_.distance_m += robot.track.distance_m;
      const RobotMemory& memory = robot.explorer.memory();
      if (rfid() && memory.has_coarse()) {
        const double c = memory.coarse_limits().resolution_m();
        robot.track.coarse_read_m2 = static_cast<double>(memory.explored_count()) * c * c;
      }
      const GridMap<float>& lo = robot.explorer.map().log_odds();
      for (std::size_t i = 0; i < lo.data().size(); ++i) {
        if (std::abs(lo.data()[i]) > std::abs(team.log_odds().data()[i])) {
          team.set_log_odds(limits_.unlinear(i), lo.data()[i]);
        }
      }
      result_.robots.push_back(std::move(robot.track));
    }
    result_.team_map = team.to_ros();
    result_.score = result_.distance_m > 0.0 ? result_.explored_m2 / result_.distance_m : 0.0;
    return std::move(result_);
  }

  const world::World& world_;
  ExploreConfig config_;
  std::vector<PlanRecord>* plan_log_;  ///< nullptr: no plan log
  MapLimits limits_;
  const GridMap<std::uint8_t>& explorable_;  ///< the site's (it outlives the run)
  GridMap<std::uint32_t> observed_;  ///< bit r: robot r's own laser saw the cell
  std::vector<bool> victim_found_;
  std::vector<RobotState> robots_;
  std::vector<Tag> tags_;
  ExplorationResult result_;
};

}  // namespace

ExplorationSite make_exploration_site(const world::World& world, const ExploreConfig& config) {
  config.validate();
  ExplorationSite site;
  site.robot_radius_m = config.robot_radius_m;
  site.map_resolution_m = config.map_resolution_m;
  site.map_margin_m = config.map_margin_m;
  site.limits = robot_map_limits(world, config);
  const GridMap<std::uint8_t> component = world::largest_free_component(world);
  site.explorable = GridMap<std::uint8_t>(site.limits, 0);
  for (std::size_t i = 0; i < site.limits.cell_count(); ++i) {
    const CellIndex w = component.limits().cell_of(site.limits.center_of(site.limits.unlinear(i)));
    site.explorable.data()[i] = component.get(w).value_or(0);
  }
  const GridMap<float> clearance = world::obstacle_distance(world);
  for (std::size_t i = 0; i < component.data().size(); ++i) {
    if (component.data()[i] != 0 &&
        clearance.data()[i] >= config.robot_radius_m + kStartClearanceM) {
      site.start_positions.push_back(component.limits().center_of(component.limits().unlinear(i)));
    }
  }
  if (site.start_positions.empty()) {
    throw std::invalid_argument("explore: no free cell to start a robot");
  }
  return site;
}

ExplorationResult run_team_exploration(const world::World& world,
                                       const ExploreConfig& config,
                                       std::uint64_t seed,
                                       std::vector<PlanRecord>* plan_log) {
  return run_team_exploration(world, make_exploration_site(world, config), config, seed,
                              plan_log);
}

ExplorationResult run_team_exploration(const world::World& world,
                                       const ExplorationSite& site,
                                       const ExploreConfig& config,
                                       std::uint64_t seed,
                                       std::vector<PlanRecord>* plan_log) {
  return TeamRun(world, site, config, seed, plan_log).run();
}

}  // namespace rfidslam::explore
