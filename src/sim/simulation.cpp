// Lockstep simulation of robots in a shared world.
#include "rfidslam/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/core/version.hpp"
#include "rfidslam/world/queries.hpp"
#include "robot_sim.hpp"

namespace rfidslam::sim {

namespace {

std::uint64_t max_tag_id(const world::World& world) {
  std::uint64_t id = 0;
  for (const world::UhfTag& t : world.uhf_tags) id = std::max(id, t.id.value);
  for (const world::HfTag& t : world.hf_tags) id = std::max(id, t.id.value);
  return id;
}

std::uint64_t string_hash(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a: stable across platforms
  for (const char c : s) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
  return h;
}

TagIndex hf_index_of(const world::World& world) {
  const MapLimits& l = world.materials.limits();
  const Vec2 hi = l.origin_m() + Vec2(l.width_m(), l.height_m());
  TagIndex index(l.origin_m(), hi, 1.0);
  for (const world::HfTag& t : world.hf_tags) index.insert(t.position);
  return index;
}

std::vector<TagTruth> tag_truth_of(const world::World& world) {
  std::vector<TagTruth> tags;
  for (const world::UhfTag& t : world.uhf_tags) {
    tags.push_back({t.id, TagTruth::Kind::kUhf, t.position, t.facing_rad});
  }
  for (const world::HfTag& t : world.hf_tags)
    tags.push_back({t.id, TagTruth::Kind::kHf, t.position, 0.0});
  return tags;
}

const SimulationConfig& validated(const SimulationConfig& config) {
  config.validate();
  return config;
}

}  // namespace

void SimulationConfig::validate() const {
  if (!(step_s > 0.0 && step_s <= 0.2)) throw ConfigError("step_s: must be in (0, 0.2] s");
  if (!(max_time_s > 0.0) || !std::isfinite(max_time_s)) {
    throw ConfigError("max_time_s: must be positive and finite");
  }
}

struct Simulation::Impl {
  SimulationConfig config;
  SharedWorld shared;
  std::vector<RobotSim> robots;
  std::int64_t step = 0;

  RobotSim& robot(RobotId id) {
    if (id.value >= robots.size()) throw std::invalid_argument("Simulation: unknown robot id");
    return robots[id.value];
  }
};

Simulation::Simulation(const world::World& world, const SimulationConfig& config)
    : impl_(std::make_unique<Impl>(Impl{
          validated(config),
          SharedWorld{world, world::obstacle_distance(world), hf_index_of(world),
                      max_tag_id(world) + 1, mix64(string_hash(world.name) ^ config.fading_seed)},
          {},
          0})) {}

Simulation::~Simulation() = default;

RobotId Simulation::add_robot(const RobotConfig& robot, const Pose2& start, double start_time_s) {
  robot.validate();
  if (!world::is_drivable(impl_->shared.world, start.translation())) {
    throw std::invalid_argument("Simulation: start pose is not on free ground");
  }
  const RobotId id{static_cast<std::uint32_t>(impl_->robots.size())};
  const auto start_step =
      std::max<std::int64_t>(impl_->step, std::llround(start_time_s / impl_->config.step_s));
  impl_->robots.emplace_back(robot, id, start, start_step, impl_->config.step_s, impl_->shared,
                             derive_seed(impl_->config.seed, id.value));
  RunInfo& info = impl_->robots.back().run().info;
  info.producer = "rfidslam simulate";
  info.version = version();
  info.seed = impl_->config.seed;
  info.world = impl_->shared.world.name;
  info.parameters["start_time_s"] = std::to_string(start_time_s);
  info.parameters["step_s"] = std::to_string(impl_->config.step_s);
  return id;
}

void Simulation::set_path(RobotId robot, std::vector<Vec2> waypoints) {
  impl_->robot(robot).set_path(std::move(waypoints));
}

void Simulation::step() {
  for (RobotSim& r : impl_->robots) r.step(impl_->step, impl_->shared);
  ++impl_->step;
}

double Simulation::run_until_idle() {
  const auto last = std::llround(impl_->config.max_time_s / impl_->config.step_s);
  auto busy = [&] {
    return std::any_of(impl_->robots.begin(), impl_->robots.end(),
                       [&](const RobotSim& r) { return !r.started(impl_->step) || !r.idle(); });
  };
  while (impl_->step < last && busy()) step();
  // One more step records the final state of every robot.
  if (impl_->step < last) step();
  return time_s();
}

double Simulation::time_s() const {
  return static_cast<double>(impl_->step) * impl_->config.step_s;
}

std::size_t Simulation::robot_count() const { return impl_->robots.size(); }

RobotStatus Simulation::status(RobotId robot) const {
  const RobotSim& r = impl_->robot(robot);
  return {r.pose(), r.idle(), r.slipping(), r.stuck(), r.distance_m(), r.tags_left()};
}

const Run& Simulation::run(RobotId robot) const { return impl_->robot(robot).run(); }

std::vector<Run> Simulation::take_runs() {
  std::vector<Run> runs;
  const std::vector<TagTruth> tags = tag_truth_of(impl_->shared.world);
  for (RobotSim& r : impl_->robots) {
    Run run = std::move(r.run());
    run.tag_truth = tags;
    for (const world::Victim& v : impl_->shared.world.victims)
      run.victim_truth.push_back({v.id, v.position});
    runs.push_back(std::move(run));
  }
  return runs;
}

const world::World& Simulation::world() const { return impl_->shared.world; }

Run simulate_robot(const world::World& world,
                   const RobotConfig& robot,
                   const Pose2& start,
                   const std::vector<Vec2>& waypoints,
                   const SimulationConfig& config) {
  Simulation sim(world, config);
  const RobotId id = sim.add_robot(robot, start);
  sim.set_path(id, waypoints);
  sim.run_until_idle();
  return std::move(sim.take_runs().front());
}

}  // namespace rfidslam::sim
