#include "rfidslam/io/run_io.hpp"

#include <optional>
#include <set>
#include <stdexcept>
#include <type_traits>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/atomic_file.hpp"
#include "rfidslam/io/json_lines.hpp"
#include "rfidslam/io/text_reader.hpp"
#include "rfidslam/io/yaml_fields.hpp"

namespace rfidslam::io {
namespace fs = std::filesystem;
namespace {

constexpr int kRunFormatVersion = 1;
constexpr const char* kRunInfoFile = "run.yaml";

// ---- one record <-> one JSON object, per stream ---------------------------------------------

void write_record(JsonLineWriter& w, const WheelTicks& r) {
  w.real("t_s", r.t_s).integers("ticks", r.ticks);
}

void read_record(JsonRecord& j, WheelTicks& r) {
  r.t_s = j.real("t_s");
  const nlohmann::json& ticks = j.array("ticks");
  if (ticks.size() != r.ticks.size()) {
    j.fail("ticks", "expected 4 counts (front-left, front-right, rear-left, rear-right), got " +
                        std::to_string(ticks.size()));
  }
  for (std::size_t i = 0; i < r.ticks.size(); ++i) {
    r.ticks[i] = j.integer_value(ticks[i], "ticks[" + std::to_string(i) + "]");
  }
}

void write_record(JsonLineWriter& w, const ImuReading& r) {
  w.real("t_s", r.t_s).real("yaw_rad", r.yaw_rad).real("yaw_rate_rad_s", r.yaw_rate_rad_s);
}

void read_record(JsonRecord& j, ImuReading& r) {
  r.t_s = j.real("t_s");
  r.yaw_rad = j.real("yaw_rad");
  r.yaw_rate_rad_s = j.real("yaw_rate_rad_s");
}

void write_record(JsonLineWriter& w, const LaserScan& r) {
  w.real("t_s", r.t_s)
      .real("angle_min_rad", r.angle_min_rad)
      .real("angle_increment_rad", r.angle_increment_rad)
      .real("range_max_m", r.range_max_m)
      .reals32("ranges_m", r.ranges_m);
}

void read_record(JsonRecord& j, LaserScan& r) {
  r.t_s = j.real("t_s");
  r.angle_min_rad = j.real("angle_min_rad");
  r.angle_increment_rad = j.real("angle_increment_rad");
  r.range_max_m = j.real("range_max_m");
  if (!(r.range_max_m > 0.0)) j.fail("range_max_m", "must be positive");
  const nlohmann::json& ranges = j.array("ranges_m");
  r.ranges_m.resize(ranges.size());
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const std::string field = "ranges_m[" + std::to_string(i) + "]";
    r.ranges_m[i] = j.real32_value(ranges[i], field);
    if (r.ranges_m[i] < 0.0f) j.fail(field, "range must not be negative");
  }
}

void write_pose(JsonLineWriter& w, const Pose2& p) {
  w.real("x", p.x()).real("y", p.y()).real("yaw_rad", p.yaw());
}

Pose2 read_pose(JsonRecord& j) {
  const double x = j.real("x");
  const double y = j.real("y");
  return {x, y, j.real("yaw_rad")};
}

void write_record(JsonLineWriter& w, const StampedPose& r) {
  w.real("t_s", r.t_s);
  write_pose(w, r.pose);
}

void read_record(JsonRecord& j, StampedPose& r) {
  r.t_s = j.real("t_s");
  r.pose = read_pose(j);
}

void write_record(JsonLineWriter& w, const TruthState& r) {
  w.real("t_s", r.t_s);
  write_pose(w, r.pose);
  w.boolean("slipping", r.slipping).boolean("stuck", r.stuck);
}

void read_record(JsonRecord& j, TruthState& r) {
  r.t_s = j.real("t_s");
  r.pose = read_pose(j);
  r.slipping = j.boolean("slipping");
  r.stuck = j.boolean("stuck");
}

template <typename TagEvent>
  requires std::is_same_v<TagEvent, HfTagRead> || std::is_same_v<TagEvent, HfTagDrop>
void write_record(JsonLineWriter& w, const TagEvent& r) {
  w.real("t_s", r.t_s).natural("tag", r.tag.value);
}

template <typename TagEvent>
  requires std::is_same_v<TagEvent, HfTagRead> || std::is_same_v<TagEvent, HfTagDrop>
void read_record(JsonRecord& j, TagEvent& r) {
  r.t_s = j.real("t_s");
  r.tag = TagId{j.natural("tag")};
}

std::string antenna_json(const UhfAntennaReads& a) {
  std::string tags = "[";
  for (const UhfTagCount& t : a.tags) {
    if (tags.size() > 1) tags += ',';
    tags += JsonLineWriter().natural("tag", t.tag.value).natural("count", t.count).str();
  }
  return JsonLineWriter().natural("antenna", a.antenna).raw("tags", tags + "]").str();
}

void write_record(JsonLineWriter& w, const UhfInquiry& r) {
  std::string antennas = "[";
  for (const UhfAntennaReads& a : r.antennas) {
    if (antennas.size() > 1) antennas += ',';
    antennas += antenna_json(a);
  }
  w.real("t_s", r.t_s).real("power_dbm", r.power_dbm).raw("antennas", antennas + "]");
}

std::uint32_t natural32(JsonRecord& j, const std::string& key) {
  const std::uint64_t v = j.natural(key);
  if (v > 0xffffffffu) j.fail(key, "value does not fit 32 bits");
  return static_cast<std::uint32_t>(v);
}

UhfAntennaReads read_antenna(JsonRecord& a) {
  UhfAntennaReads reads;
  reads.antenna = natural32(a, "antenna");
  const nlohmann::json& tags = a.array("tags");
  std::set<std::uint64_t> seen;
  for (std::size_t k = 0; k < tags.size(); ++k) {
    JsonRecord t(tags[k], a.source(), a.line_number(), a.path_of("tags[" + std::to_string(k) + "]"));
    UhfTagCount count{TagId{t.natural("tag")}, natural32(t, "count")};
    t.finish();
    if (!seen.insert(count.tag.value).second) {
      t.fail("tag", "duplicate tag " + std::to_string(count.tag.value) + " for this antenna");
    }
    reads.tags.push_back(count);
  }
  a.finish();
  return reads;
}

void read_record(JsonRecord& j, UhfInquiry& r) {
  r.t_s = j.real("t_s");
  r.power_dbm = j.real("power_dbm");
  const nlohmann::json& antennas = j.array("antennas");
  std::set<std::uint32_t> seen;
  r.antennas.clear();
  for (std::size_t i = 0; i < antennas.size(); ++i) {
    JsonRecord a(antennas[i], j.source(), j.line_number(), "antennas[" + std::to_string(i) + "]");
    r.antennas.push_back(read_antenna(a));
    if (!seen.insert(r.antennas.back().antenna).second) {
      a.fail("antenna", "duplicate antenna " + std::to_string(r.antennas.back().antenna));
    }
  }
}

const char* kind_name(TagTruth::Kind kind) { return kind == TagTruth::Kind::kHf ? "hf" : "uhf"; }

void write_record(JsonLineWriter& w, const TagTruth& r) {
  w.natural("tag", r.tag.value)
      .text("kind", kind_name(r.kind))
      .real("x", r.position.x())
      .real("y", r.position.y())
      .real("facing_rad", r.facing_rad);
}

void read_record(JsonRecord& j, TagTruth& r) {
  r.tag = TagId{j.natural("tag")};
  const std::string kind = j.text("kind");
  if (kind != "hf" && kind != "uhf") j.fail("kind", "expected \"hf\" or \"uhf\", got \"" + kind + "\"");
  r.kind = kind == "hf" ? TagTruth::Kind::kHf : TagTruth::Kind::kUhf;
  const double x = j.real("x");
  r.position = Vec2(x, j.real("y"));
  r.facing_rad = j.real("facing_rad");
}

void write_record(JsonLineWriter& w, const VictimTruth& r) {
  w.natural("id", r.id).real("x", r.position.x()).real("y", r.position.y());
}

void read_record(JsonRecord& j, VictimTruth& r) {
  r.id = natural32(j, "id");
  const double x = j.real("x");
  r.position = Vec2(x, j.real("y"));
}

// ---- streams: ordering and uniqueness --------------------------------------------------------

template <typename T>
constexpr bool kTimed = requires(const T& r) { r.t_s; };

/// The id that must be unique within an untimed stream.
std::uint64_t unique_key(const TagTruth& r) { return r.tag.value; }
std::uint64_t unique_key(const VictimTruth& r) { return r.id; }
const char* unique_field(const TagTruth&) { return "tag"; }
const char* unique_field(const VictimTruth&) { return "id"; }

/// Checks stream order (timed) or id uniqueness (untimed); returns a message or empty.
template <typename T>
class StreamChecker {
 public:
  std::string check(const T& r) {
    if constexpr (kTimed<T>) {
      if (last_t_ && r.t_s < *last_t_) {
        return "time goes backwards: " + format_real(r.t_s) + " after " + format_real(*last_t_);
      }
      last_t_ = r.t_s;
    } else {
      if (!seen_.insert(unique_key(r)).second) {
        return "duplicate " + std::string(unique_field(r)) + " " + std::to_string(unique_key(r));
      }
    }
    return {};
  }
  static const char* field(const T& r) {
    if constexpr (kTimed<T>) {
      (void)r;
      return "t_s";
    } else {
      return unique_field(r);
    }
  }

 private:
  std::optional<double> last_t_;
  std::set<std::uint64_t> seen_;
};

bool is_blank_line(std::string_view line) {
  return line.find_first_not_of(" \t\r") == std::string_view::npos;
}

template <typename T>
std::vector<T> parse_records(std::string_view text, const std::string& source) {
  std::vector<T> records;
  StreamChecker<T> checker;
  LineReader lines(text, source);
  std::string_view line;
  while (lines.next(line)) {
    if (is_blank_line(line)) continue;
    JsonRecord j(line, source, lines.line_number());
    T record;
    read_record(j, record);
    j.finish();
    if (const std::string problem = checker.check(record); !problem.empty()) {
      j.fail(checker.field(record), problem);
    }
    records.push_back(std::move(record));
  }
  return records;
}

template <typename T>
std::string format_records(const std::vector<T>& records, std::string_view file) {
  std::string out;
  StreamChecker<T> checker;
  for (std::size_t i = 0; i < records.size(); ++i) {
    JsonLineWriter w;
    try {
      write_record(w, records[i]);
    } catch (const std::invalid_argument& e) {
      throw IoError(std::string(file), i + 1, "", e.what());
    }
    if (const std::string problem = checker.check(records[i]); !problem.empty()) {
      throw IoError(std::string(file), i + 1, checker.field(records[i]), problem);
    }
    out += w.str();
    out += '\n';
  }
  return out;
}

/// Calls f with the vector that holds `stream` in `run` (const or not).
template <typename RunT, typename F>
decltype(auto) with_stream(RunT& run, RunStream stream, F&& f) {
  switch (stream) {
    case RunStream::kWheelTicks: return f(run.wheel_ticks);
    case RunStream::kImu: return f(run.imu);
    case RunStream::kScans: return f(run.scans);
    case RunStream::kOdometry: return f(run.odometry);
    case RunStream::kHfReads: return f(run.hf_reads);
    case RunStream::kHfDrops: return f(run.hf_drops);
    case RunStream::kUhfInquiries: return f(run.uhf_inquiries);
    case RunStream::kTruth: return f(run.truth);
    case RunStream::kTagTruth: return f(run.tag_truth);
    case RunStream::kVictims: break;
  }
  return f(run.victim_truth);
}

// ---- run.yaml -------------------------------------------------------------------------------

void read_description(YamlFields f, RobotDescription& d) {
  f.get("name", d.name);
  f.get("ticks_per_metre", d.ticks_per_metre);
  f.get("track_width_m", d.track_width_m);
  f.get("wheelbase_m", d.wheelbase_m);
  f.get("T_robot_laser", d.T_robot_laser);
  f.get("T_robot_hf_antenna", d.T_robot_hf_antenna);
  f.get("hf_antenna_size_m", d.hf_antenna_size_m);
  f.get("T_robot_uhf_antennas", d.T_robot_uhf_antennas);
  f.finish();
}

std::string yaml_pose(const Pose2& p) { return yaml_reals({p.x(), p.y(), p.yaw()}); }

std::string format_description(const RobotDescription& d) {
  std::string out = "robot_description:\n";
  out += "  name: " + yaml_quoted(d.name) + "\n";
  out += "  ticks_per_metre: " + yaml_real(d.ticks_per_metre) + "\n";
  out += "  track_width_m: " + yaml_real(d.track_width_m) + "\n";
  out += "  wheelbase_m: " + yaml_real(d.wheelbase_m) + "\n";
  out += "  T_robot_laser: " + yaml_pose(d.T_robot_laser) + "\n";
  out += "  T_robot_hf_antenna: " + yaml_pose(d.T_robot_hf_antenna) + "\n";
  out += "  hf_antenna_size_m: " +
         yaml_reals({d.hf_antenna_size_m.x(), d.hf_antenna_size_m.y()}) + "\n";
  out += "  T_robot_uhf_antennas:";
  if (d.T_robot_uhf_antennas.empty()) out += " []";
  for (const Pose2& p : d.T_robot_uhf_antennas) out += "\n    - " + yaml_pose(p);
  return out + "\n";
}

void check_antennas(const Run& run, const std::string& source) {
  const std::size_t count = run.info.robot_description.T_robot_uhf_antennas.size();
  for (std::size_t i = 0; i < run.uhf_inquiries.size(); ++i) {
    for (const UhfAntennaReads& a : run.uhf_inquiries[i].antennas) {
      if (a.antenna >= count) {
        throw IoError(source, 0, "antenna",
                      "inquiry " + std::to_string(i + 1) + " names antenna " +
                          std::to_string(a.antenna) + ", but run.yaml describes " +
                          std::to_string(count) + " UHF antennas");
      }
    }
  }
}

}  // namespace

std::string_view run_stream_file(RunStream stream) {
  switch (stream) {
    case RunStream::kWheelTicks: return "wheel_ticks.jsonl";
    case RunStream::kImu: return "imu.jsonl";
    case RunStream::kScans: return "scans.jsonl";
    case RunStream::kOdometry: return "odometry.jsonl";
    case RunStream::kHfReads: return "hf_reads.jsonl";
    case RunStream::kHfDrops: return "hf_drops.jsonl";
    case RunStream::kUhfInquiries: return "uhf_inquiries.jsonl";
    case RunStream::kTruth: return "truth.jsonl";
    case RunStream::kTagTruth: return "tags_truth.jsonl";
    case RunStream::kVictims: break;
  }
  return "victims.jsonl";
}

std::size_t run_stream_size(const Run& run, RunStream stream) {
  return with_stream(run, stream, [](const auto& v) { return v.size(); });
}

bool run_stream_span(const Run& run, RunStream stream, double& first_s, double& last_s) {
  return with_stream(run, stream, [&](const auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    if constexpr (kTimed<T>) {
      if (v.empty()) return false;
      first_s = v.front().t_s;
      last_s = v.back().t_s;
      return true;
    } else {
      return false;
    }
  });
}

void parse_run_stream(std::string_view text, RunStream stream, const std::string& source,
                      Run& run) {
  with_stream(run, stream, [&](auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    v = parse_records<T>(text, source);
  });
}

std::string format_run_stream(const Run& run, RunStream stream) {
  return with_stream(run, stream,
                     [&](const auto& v) { return format_records(v, run_stream_file(stream)); });
}

RunInfo parse_run_info(const std::string& yaml_text, const std::string& source) {
  RunInfo info;
  try {
    YamlFields f(load_yaml_text(yaml_text, source), source);
    int format = 0;
    f.require("format", format);
    if (format != kRunFormatVersion) {
      throw ConfigError(source + ": format: unsupported run folder format " +
                        std::to_string(format) + " (this build reads 1)");
    }
    f.get("producer", info.producer);
    f.get("version", info.version);
    f.get("seed", info.seed);
    f.get("world", info.world);
    f.get("robot", info.robot.value);
    read_description(f.child("robot_description"), info.robot_description);
    f.get("parameters", info.parameters);
    f.finish();
  } catch (const ConfigError& e) {
    throw IoError(e.what());
  }
  return info;
}

std::string format_run_info(const RunInfo& info) {
  std::string out = "# rfidslam run folder (docs/formats.md)\n";
  out += "format: " + std::to_string(kRunFormatVersion) + "\n";
  out += "producer: " + yaml_quoted(info.producer) + "\n";
  out += "version: " + yaml_quoted(info.version) + "\n";
  out += "seed: " + std::to_string(info.seed) + "\n";
  out += "world: " + yaml_quoted(info.world) + "\n";
  out += "robot: " + std::to_string(info.robot.value) + "\n";
  out += format_description(info.robot_description);
  out += "parameters:";
  if (info.parameters.empty()) out += " {}";
  for (const auto& [key, value] : info.parameters) {
    out += "\n  " + yaml_quoted(key) + ": " + yaml_quoted(value);
  }
  return out + "\n";
}

Run read_run(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw IoError(dir.string(), 0, "", "not a run folder");
  const fs::path info_path = dir / kRunInfoFile;
  if (!fs::exists(info_path)) throw IoError(info_path.string(), 0, "", "missing run.yaml");
  Run run;
  run.info = parse_run_info(read_text_file(info_path), info_path.string());
  for (const RunStream stream : kRunStreams) {
    const fs::path path = dir / run_stream_file(stream);
    if (fs::exists(path)) parse_run_stream(read_text_file(path), stream, path.string(), run);
  }
  check_antennas(run, (dir / run_stream_file(RunStream::kUhfInquiries)).string());
  return run;
}

void write_run(const fs::path& dir, const Run& run) {
  std::vector<std::pair<std::string, std::string>> files;
  files.emplace_back(kRunInfoFile, format_run_info(run.info));
  for (const RunStream stream : kRunStreams) {
    if (run_stream_size(run, stream) == 0) continue;
    files.emplace_back(run_stream_file(stream), format_run_stream(run, stream));
  }
  check_antennas(run, std::string(run_stream_file(RunStream::kUhfInquiries)));
  AtomicDirectory out(dir);
  for (const auto& [name, text] : files) write_file_atomic(out.path() / name, text);
  out.commit();
}

}  // namespace rfidslam::io
