#include "rfidslam/io/carmen.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/run_io.hpp"
#include "rfidslam/io/text_reader.hpp"

namespace rfidslam::io {
namespace {

constexpr std::size_t kMaxBeams = 100000;

// A laser record before times are made relative and the range maximum is known.
struct RawScan {
  double stamp = 0.0;
  std::vector<float> ranges;
  std::optional<double> angle_min;
  std::optional<double> angle_increment;
  std::optional<double> range_max;
  std::optional<Pose2> pose;      // corrected pose (FLASER x y theta, ROBOTLASER1 robot pose)
  std::optional<Pose2> odometry;  // FLASER odom fields
};

// Ranges are stored as float: anything longer than any laser (and than float) is an error, not
// an infinity (found by fuzz_carmen: 1.5e77 became inf).
constexpr double kMaxRangeM = 1.0e6;

std::vector<float> read_ranges(Tokens& tokens, std::size_t count) {
  std::vector<float> ranges;
  ranges.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::string field = "range[" + std::to_string(i) + "]";
    const double r = tokens.real(field);
    if (r < 0.0) tokens.fail(field, "negative range");
    if (r > kMaxRangeM) tokens.fail(field, "range beyond " + std::to_string(kMaxRangeM) + " m");
    ranges.push_back(static_cast<float>(r));
  }
  return ranges;
}

std::size_t beam_count(Tokens& tokens, std::string_view field) {
  const std::uint64_t n = tokens.natural(field);
  if (n == 0 || n > kMaxBeams) tokens.fail(field, "must be between 1 and " + std::to_string(kMaxBeams));
  return static_cast<std::size_t>(n);
}

Pose2 read_pose(Tokens& tokens, std::string_view prefix) {
  const std::string p(prefix);
  const double x = tokens.real(p + "x");
  const double y = tokens.real(p + "y");
  const double theta = tokens.real(p + "theta");
  return {x, y, theta};
}

// FLASER num_readings r_1..r_n x y theta odom_x odom_y odom_theta ipc_timestamp ipc_hostname
// logger_timestamp
RawScan parse_flaser(Tokens& tokens) {
  RawScan s;
  const std::size_t n = beam_count(tokens, "num_readings");
  s.ranges = read_ranges(tokens, n);
  s.pose = read_pose(tokens, "");
  s.odometry = read_pose(tokens, "odom_");
  s.stamp = tokens.real("ipc_timestamp");
  tokens.word("ipc_hostname");
  tokens.real("logger_timestamp");
  if (!tokens.done()) {
    tokens.fail("num_readings", "more values than num_readings = " + std::to_string(n) + " implies");
  }
  return s;
}

// ROBOTLASER1 laser_type start_angle fov angular_resolution maximum_range accuracy
// remission_mode num_readings r... num_remissions rem... laser_x laser_y laser_theta robot_x
// robot_y robot_theta tv rv forward_safety side_safety turn_axis ipc_timestamp host logger_ts
RawScan parse_robotlaser1(Tokens& tokens) {
  RawScan s;
  tokens.integer("laser_type");
  s.angle_min = tokens.real("start_angle");
  tokens.real("field_of_view");
  s.angle_increment = tokens.real("angular_resolution");
  if (!(*s.angle_increment > 0.0)) tokens.fail("angular_resolution", "must be positive");
  s.range_max = tokens.real("maximum_range");
  tokens.real("accuracy");
  tokens.integer("remission_mode");
  const std::size_t n = beam_count(tokens, "num_readings");
  s.ranges = read_ranges(tokens, n);
  const std::uint64_t remissions = tokens.natural("num_remissions");
  if (remissions > kMaxBeams) tokens.fail("num_remissions", "too many");
  for (std::uint64_t i = 0; i < remissions; ++i) tokens.real("remission");
  read_pose(tokens, "laser_");
  s.pose = read_pose(tokens, "robot_");
  for (const char* f : {"tv", "rv", "forward_safety_dist", "side_safety_dist", "turn_axis"}) {
    tokens.real(f);
  }
  s.stamp = tokens.real("ipc_timestamp");
  tokens.word("ipc_hostname");
  tokens.real("logger_timestamp");
  if (!tokens.done()) tokens.fail("num_readings", "more values than the record's counts imply");
  return s;
}

// ODOM x y theta tv rv accel ipc_timestamp ipc_hostname logger_timestamp
StampedPose parse_odom(Tokens& tokens) {
  const Pose2 pose = read_pose(tokens, "");
  tokens.real("tv");
  tokens.real("rv");
  tokens.real("accel");
  const double stamp = tokens.real("ipc_timestamp");
  tokens.word("ipc_hostname");
  tokens.real("logger_timestamp");
  tokens.finish();
  return {stamp, pose};
}

void add_pose(Run& run, double t, const Pose2& pose, LogPoseRole role) {
  if (role != LogPoseRole::kTruth) run.odometry.push_back({t, pose});
  if (role != LogPoseRole::kOdometry) run.truth.push_back({t, pose, false, false});
}

// Builds the run from raw laser records: relative times, angles and the range maximum.
Run make_run(const std::vector<RawScan>& raw, const LaserLogOptions& options,
             const std::string& producer) {
  double log_max = 0.0;
  for (const RawScan& s : raw) {
    for (float r : s.ranges) log_max = std::max(log_max, static_cast<double>(r));
  }
  Run run;
  run.info.producer = producer;
  const double origin = raw.front().stamp;
  run.info.parameters[std::string(kTimeOriginKey)] = format_real(origin);
  for (const RawScan& s : raw) {
    LaserScan scan;
    scan.t_s = s.stamp - origin;
    const double n = static_cast<double>(s.ranges.size());
    scan.angle_increment_rad = s.angle_increment.value_or(n > 1 ? options.fov_rad / (n - 1) : options.fov_rad);
    scan.angle_min_rad = s.angle_min.value_or(-0.5 * options.fov_rad);
    scan.range_max_m = s.range_max.value_or(options.range_max_m > 0.0 ? options.range_max_m : log_max);
    scan.ranges_m = s.ranges;
    run.scans.push_back(std::move(scan));
    const double t = s.stamp - origin;
    if (s.odometry) run.odometry.push_back({t, *s.odometry});
    if (s.pose && s.odometry) {
      // FLASER: the odom fields are the odometry; x y theta is truth only when asked for.
      if (options.pose_role != LogPoseRole::kOdometry) run.truth.push_back({t, *s.pose, false, false});
    } else if (s.pose) {
      add_pose(run, t, *s.pose, options.pose_role);
    }
  }
  return run;
}

}  // namespace

std::string read_maybe_gzip(const std::filesystem::path& path) {
  gzFile file = gzopen(path.c_str(), "rb");  // reads plain files unchanged
  if (file == nullptr) throw IoError(path.string(), 0, "", "cannot open");
  std::string out;
  char buffer[1 << 16];
  for (;;) {
    const int n = gzread(file, buffer, sizeof buffer);
    if (n < 0) {
      int code = 0;
      const std::string message = gzerror(file, &code);
      gzclose(file);
      throw IoError(path.string(), 0, "", "cannot decompress: " + message);
    }
    if (n == 0) break;
    out.append(buffer, static_cast<std::size_t>(n));
  }
  gzclose(file);
  return out;
}

Run parse_carmen_log(std::string_view text, const std::string& source, const LaserLogOptions& options) {
  LineReader lines(text, source);
  std::string_view line;
  std::vector<RawScan> raw;
  std::vector<StampedPose> odom_lines;
  std::optional<double> last_stamp;
  std::size_t reordered = 0;
  while (lines.next(line)) {
    if (is_blank_or_comment(line)) continue;
    Tokens tokens(line, source, lines.line_number());
    const std::string_view type = tokens.word("type");
    if (type == "FLASER" || type == "ROBOTLASER1") {
      RawScan s = type == "FLASER" ? parse_flaser(tokens) : parse_robotlaser1(tokens);
      if (last_stamp && s.stamp < *last_stamp - options.max_time_jitter_s) {
        tokens.fail("ipc_timestamp", "time goes backwards (" + format_real(s.stamp) + " after " +
                                         format_real(*last_stamp) + ")");
      }
      if (last_stamp && s.stamp < *last_stamp) ++reordered;
      last_stamp = std::max(s.stamp, last_stamp.value_or(s.stamp));
      raw.push_back(std::move(s));
    } else if (type == "ODOM") {
      odom_lines.push_back(parse_odom(tokens));
    }
  }
  if (raw.empty()) throw IoError(source, 0, "", "no FLASER or ROBOTLASER1 lines");
  std::stable_sort(raw.begin(), raw.end(), [](const RawScan& a, const RawScan& b) { return a.stamp < b.stamp; });
  Run run = make_run(raw, options, "carmen log " + source);
  run.info.parameters["reordered"] = std::to_string(reordered);
  if (run.odometry.empty() && !odom_lines.empty()) {
    // Real logs' ODOM stamps jitter by milliseconds: keep them in order of time.
    std::stable_sort(odom_lines.begin(), odom_lines.end(),
                     [](const StampedPose& a, const StampedPose& b) { return a.t_s < b.t_s; });
    const double origin = raw.front().stamp;
    for (StampedPose p : odom_lines) {
      p.t_s -= origin;
      run.odometry.push_back(p);
    }
  }
  return run;
}

Run read_carmen_log(const std::filesystem::path& path, const LaserLogOptions& options) {
  return parse_carmen_log(read_maybe_gzip(path), path.string(), options);
}

Run parse_scan_json(std::string_view text, const std::string& source, const LaserLogOptions& options) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const std::size_t end = std::min(e.byte, text.size());
    const auto line = static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(end), '\n')) + 1;
    throw IoError(source, line, "", std::string("not JSON: ") + e.what());
  } catch (const nlohmann::json::exception& e) {  // e.g. out_of_range: a number beyond double
    throw IoError(source, 0, "", std::string("not readable JSON: ") + e.what());
  }
  if (!doc.is_object() || !doc.contains("map") || !doc["map"].is_object()) {
    throw IoError(source, 0, "map", "expected an object {\"map\": {\"<stamp>\": {...}}}");
  }
  std::vector<RawScan> raw;
  for (const auto& item : doc["map"].items()) {
    // Not a structured binding: clang 14 (the fuzz build) cannot capture one in a lambda.
    const std::string& key = item.key();
    const nlohmann::json& record = item.value();
    const std::string field = "map." + key;
    const std::optional<double> stamp = parse_real(key);
    if (!stamp) throw IoError(source, 0, field, "stamp is not a number");
    if (!record.is_object()) throw IoError(source, 0, field, "expected an object");
    const auto number = [&](const char* name) {
      if (!record.contains(name) || !record[name].is_number()) {
        throw IoError(source, 0, field + "." + name, "missing or not a number");
      }
      return record[name].get<double>();
    };
    RawScan s;
    s.stamp = *stamp;
    const Pose2 pose(number("x"), number("y"), number("theta"));
    s.pose = pose;
    if (!record.contains("range") || !record["range"].is_array() || record["range"].empty()) {
      throw IoError(source, 0, field + ".range", "expected a non-empty array");
    }
    for (std::size_t i = 0; i < record["range"].size(); ++i) {
      const nlohmann::json& r = record["range"][i];
      const std::string rf = field + ".range[" + std::to_string(i) + "]";
      if (!r.is_number()) throw IoError(source, 0, rf, "not a number");
      const double v = r.get<double>();
      if (!std::isfinite(v) || v < 0.0 || v > kMaxRangeM) {
        throw IoError(source, 0, rf, "not a range in [0, " + std::to_string(kMaxRangeM) + "] m");
      }
      s.ranges.push_back(static_cast<float>(v));
    }
    if (!raw.empty() && s.ranges.size() != raw.front().ranges.size()) {
      throw IoError(source, 0, field + ".range", "has " + std::to_string(s.ranges.size()) +
                                                     " beams, the first scan " +
                                                     std::to_string(raw.front().ranges.size()));
    }
    raw.push_back(std::move(s));
  }
  if (raw.empty()) throw IoError(source, 0, "map", "no scans");
  std::stable_sort(raw.begin(), raw.end(), [](const RawScan& a, const RawScan& b) { return a.stamp < b.stamp; });
  return make_run(raw, options, "scan json " + source);
}

Run read_any_run(const std::filesystem::path& path) {
  if (std::filesystem::is_directory(path)) return read_run(path);
  std::ifstream in(path);
  char first = 0;
  in >> first;
  if (path.extension() == ".json" || first == '{') return read_scan_json(path);
  return read_carmen_log(path);
}

Run read_scan_json(const std::filesystem::path& path, const LaserLogOptions& options) {
  return parse_scan_json(read_text_file(path), path.string(), options);
}

std::vector<LogRelation> parse_relations(std::string_view text, const std::string& source) {
  LineReader lines(text, source);
  std::string_view line;
  std::vector<LogRelation> out;
  while (lines.next(line)) {
    if (is_blank_or_comment(line)) continue;
    Tokens tokens(line, source, lines.line_number());
    LogRelation r;
    r.t1_s = tokens.real("timestamp1");
    r.t2_s = tokens.real("timestamp2");
    const double x = tokens.real("x");
    const double y = tokens.real("y");
    tokens.real("z");
    tokens.real("roll");
    tokens.real("pitch");
    const double yaw = tokens.real("yaw");
    tokens.finish();
    r.T_1_2 = Pose2(x, y, yaw);
    out.push_back(r);
  }
  return out;
}

std::vector<LogRelation> read_relations(const std::filesystem::path& path) {
  return parse_relations(read_text_file(path), path.string());
}

void clip_laser_range(Run& run, double max_range_m) {
  if (!(max_range_m > 0.0)) throw std::invalid_argument("clip_laser_range: range must be positive");
  for (LaserScan& scan : run.scans) {
    for (float& r : scan.ranges_m) r = std::min(r, static_cast<float>(max_range_m));
    scan.range_max_m = std::min(scan.range_max_m, max_range_m);
  }
}

}  // namespace rfidslam::io
