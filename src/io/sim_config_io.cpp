// Robot config YAML (read and write through one list of fields) and waypoint files.
#include "rfidslam/io/sim_config_io.hpp"

#include <functional>
#include <memory>
#include <string>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/text_reader.hpp"
#include "rfidslam/io/yaml_fields.hpp"

namespace rfidslam::io {

namespace {

// Every configurable field of a RobotConfig, once, for both reading and writing.
template <typename V>
void visit_robot(V& v, sim::RobotConfig& r) {
  v.field("name", r.name);
  v.begin("drive");
  v.field("track_width_m", r.drive.track_width_m);
  v.field("wheelbase_m", r.drive.wheelbase_m);
  v.field("radius_m", r.drive.radius_m);
  v.field("max_speed_m_s", r.drive.max_speed_m_s);
  v.field("max_turn_rate_rad_s", r.drive.max_turn_rate_rad_s);
  v.field("max_accel_m_s2", r.drive.max_accel_m_s2);
  v.field("max_turn_accel_rad_s2", r.drive.max_turn_accel_rad_s2);
  v.end();
  v.begin("controller");
  v.field("lookahead_m", r.controller.lookahead_m);
  v.field("goal_tolerance_m", r.controller.goal_tolerance_m);
  v.field("turn_in_place_rad", r.controller.turn_in_place_rad);
  v.field("heading_gain", r.controller.heading_gain);
  v.field("stuck_timeout_s", r.controller.stuck_timeout_s);
  v.field("recovery_s", r.controller.recovery_s);
  v.end();
  v.begin("encoders");
  v.field("ticks_per_metre", r.encoders.ticks_per_metre);
  v.field("rate_hz", r.encoders.rate_hz);
  v.begin("noise");
  v.field("scale_sigma", r.encoders.noise.scale_sigma);
  v.field("track_sigma", r.encoders.noise.track_sigma);
  v.field("wheel_sigma_m", r.encoders.noise.wheel_sigma_m);
  v.field("turn_sigma_rad", r.encoders.noise.turn_sigma_rad);
  v.end();
  v.end();
  v.begin("slip");
  v.field("time_fraction", r.slip.time_fraction);
  v.field("mean_episode_s", r.slip.mean_episode_s);
  v.field("min_loss", r.slip.min_loss);
  v.field("max_loss", r.slip.max_loss);
  v.field("wheel_spread", r.slip.wheel_spread);
  v.field("correlation_s", r.slip.correlation_s);
  v.field("spin_up", r.slip.spin_up);
  v.field("stuck_grip_max", r.slip.stuck_grip_max);
  v.field("firm_jitter_m_s", r.slip.firm_jitter_m_s);
  v.field("firm_jitter_share", r.slip.firm_jitter_share);
  v.field("turn_scrub_share", r.slip.turn_scrub_share);
  v.end();
  v.begin("imu");
  v.field("enabled", r.imu.enabled);
  v.field("rate_hz", r.imu.rate_hz);
  v.field("yaw_noise_rad", r.imu.yaw_noise_rad);
  v.field("rate_noise_rad_s", r.imu.rate_noise_rad_s);
  v.field("offset_sigma_rad", r.imu.offset_sigma_rad);
  v.field("offset_tau_s", r.imu.offset_tau_s);
  v.field("bias_sigma_rad_s", r.imu.bias_sigma_rad_s);
  v.field("bias_walk_rad_s_sqrt_s", r.imu.bias_walk_rad_s_sqrt_s);
  v.end();
  v.begin("laser");
  v.field("enabled", r.laser.enabled);
  v.field("rate_hz", r.laser.rate_hz);
  v.field("fov_rad", r.laser.fov_rad);
  v.field("beams", r.laser.beams);
  v.field("max_range_m", r.laser.max_range_m);
  v.field("min_range_m", r.laser.min_range_m);
  v.field("sigma_near_m", r.laser.sigma_near_m);
  v.field("sigma_relative", r.laser.sigma_relative);
  v.field("dropout_p", r.laser.dropout_p);
  v.field("T_robot_laser", r.laser.T_robot_laser);
  v.end();
  v.begin("hf");
  v.field("enabled", r.hf.enabled);
  v.field("rate_hz", r.hf.rate_hz);
  v.field("antenna_size_m", r.hf.antenna_size_m);
  v.field("T_robot_antenna", r.hf.T_robot_antenna);
  v.field("read_p", r.hf.read_p);
  v.end();
  v.begin("dropper");
  v.field("enabled", r.dropper.enabled);
  v.field("magazine", r.dropper.magazine);
  v.field("check_every_m", r.dropper.check_every_m);
  v.field("base_p", r.dropper.base_p);
  v.field("density_radius_m", r.dropper.density_radius_m);
  v.field("density_scale", r.dropper.density_scale);
  v.field("min_spacing_m", r.dropper.min_spacing_m);
  v.field("side_range_m", r.dropper.side_range_m);
  v.field("open_weight", r.dropper.open_weight);
  v.field("T_robot_dropper", r.dropper.T_robot_dropper);
  v.end();
  v.begin("uhf");
  v.field("enabled", r.uhf.enabled);
  v.field("rate_hz", r.uhf.rate_hz);
  v.field("power_dbm", r.uhf.power_dbm);
  v.field("antennas", r.uhf.T_robot_antennas);
  sim::UhfModelConfig& m = r.uhf.model;
  v.begin("model");
  v.field("reference_power_dbm", m.reference_power_dbm);
  v.field("main_range_m", m.main_range_m);
  v.field("cardioid_a", m.cardioid_a);
  v.field("p_max", m.p_max);
  v.field("tail_range_m", m.tail_range_m);
  v.field("tail_p", m.tail_p);
  v.field("tail_cos_exponent", m.tail_cos_exponent);
  v.field("back_range_m", m.back_range_m);
  v.field("back_p", m.back_p);
  v.field("max_range_m", m.max_range_m);
  v.field("path_loss_exponent", m.path_loss_exponent);
  v.field("edge_db", m.edge_db);
  v.field("fading_sigma_db", m.fading_sigma_db);
  v.field("fading_correlation_m", m.fading_correlation_m);
  v.field("shadowing_sigma_db", m.shadowing_sigma_db);
  v.field("shadowing_correlation_m", m.shadowing_correlation_m);
  v.field("wall_loss_db", m.wall_loss_db);
  v.field("facing_loss_db", m.facing_loss_db);
  v.field("mounting_loss_db", m.mounting_loss_db);
  v.field("mounting_sigma_db", m.mounting_sigma_db);
  v.field("reflection_p", m.reflection_p);
  v.field("reflection_range_m", m.reflection_range_m);
  v.field("rounds", m.rounds);
  v.end();
  v.end();
}

// Reads fields through a stack of YamlFields (one per open section).
class Reader {
 public:
  explicit Reader(YamlFields& top) { stack_.push_back(&top); }
  template <typename T>
  void field(const std::string& key, T& value) {
    stack_.back()->get(key, value);
  }
  void begin(const std::string& key) {
    owned_.push_back(std::make_unique<YamlFields>(stack_.back()->child(key)));
    stack_.push_back(owned_.back().get());
  }
  void end() {
    stack_.back()->finish();
    stack_.pop_back();
  }

 private:
  std::vector<YamlFields*> stack_;
  std::vector<std::unique_ptr<YamlFields>> owned_;
};

// Writes fields as indented YAML.
class Writer {
 public:
  void field(const std::string& key, const std::string& value) { line(key, yaml_quoted(value)); }
  void field(const std::string& key, double value) { line(key, yaml_real(value)); }
  void field(const std::string& key, int value) { line(key, std::to_string(value)); }
  void field(const std::string& key, bool value) { line(key, value ? "true" : "false"); }
  void field(const std::string& key, const Vec2& value) {
    line(key, yaml_reals({value.x(), value.y()}));
  }
  void field(const std::string& key, const Pose2& value) { line(key, pose(value)); }
  void field(const std::string& key, const std::vector<Pose2>& values) {
    std::string list = "[";
    for (std::size_t i = 0; i < values.size(); ++i) list += (i ? ", " : "") + pose(values[i]);
    line(key, list + "]");
  }
  void begin(const std::string& key) {
    out_ += indent() + key + ":\n";
    ++depth_;
  }
  void end() { --depth_; }
  const std::string& text() const { return out_; }

 private:
  static std::string pose(const Pose2& p) { return yaml_reals({p.x(), p.y(), p.yaw()}); }
  std::string indent() const { return std::string(static_cast<std::size_t>(2 * depth_), ' '); }
  void line(const std::string& key, const std::string& value) {
    out_ += indent() + key + ": " + value + "\n";
  }
  std::string out_;
  int depth_ = 0;
};

}  // namespace

sim::RobotConfig parse_robot_config(const std::string& text, const std::string& source) {
  const YAML::Node root = load_yaml_text(text, source);
  YamlFields top(root, source);
  std::string preset = "default";
  top.get("preset", preset);
  sim::RobotConfig config;
  try {
    config = sim::robot_preset(preset);
  } catch (const ConfigError& e) {
    top.fail(root["preset"], "preset", e.what());
  }
  std::string level;
  top.get("noise_level", level);
  if (!level.empty()) {
    const auto parsed = sim::parse_odometry_noise_level(level);
    if (!parsed) top.fail(root["noise_level"], "noise_level", "unknown level '" + level + "'");
    config.encoders.noise = sim::odometry_noise(*parsed);
  }
  Reader reader(top);
  visit_robot(reader, config);
  top.finish();
  try {
    config.validate();
  } catch (const ConfigError& e) {
    throw ConfigError(source + ": " + e.what());
  }
  return config;
}

sim::RobotConfig load_robot_config(const std::filesystem::path& path) {
  return parse_robot_config(read_text_file(path), path.string());
}

std::string robot_config_yaml(const sim::RobotConfig& config) {
  Writer writer;
  sim::RobotConfig copy = config;
  visit_robot(writer, copy);
  return writer.text();
}

std::vector<Vec2> parse_waypoints(const std::string& text, const std::string& source) {
  LineReader lines(text, source);
  std::vector<Vec2> points;
  std::string_view line;
  while (lines.next(line)) {
    if (is_blank_or_comment(line)) continue;
    Tokens tokens(line, source, lines.line_number());
    const double x = tokens.real("x");
    const double y = tokens.real("y");
    tokens.finish();
    points.emplace_back(x, y);
  }
  if (points.empty()) throw IoError(source, 0, "waypoints", "no waypoints in the file");
  return points;
}

std::vector<Vec2> read_waypoints(const std::filesystem::path& path) {
  return parse_waypoints(read_text_file(path), path.string());
}

}  // namespace rfidslam::io
