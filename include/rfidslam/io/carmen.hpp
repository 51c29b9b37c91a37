// Reading real 2D laser logs into Runs: CARMEN text logs (FLASER, ROBOTLASER1 and ODOM lines;
// plain or gzip-compressed), the JSON of xiaofeng419/SLAM-2D-LIDAR-SCAN
// ({"map":{"<stamp>":{"x","y","theta","range":[...]}}}), and the ground-truth relation files
// of Kümmerle et al. 2009 ("t1 t2 x y z roll pitch yaw"). Formats: docs/formats.md.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "rfidslam/core/run_data.hpp"

namespace rfidslam::io {

/// What the pose of a log's laser record is.
enum class LogPoseRole {
  kOdometry,  ///< raw wheel odometry (Run::odometry)
  kTruth,     ///< corrected pose used as (pseudo) ground truth (Run::truth)
  kBoth,      ///< both streams get it
};

/// How to interpret a laser log.
struct LaserLogOptions {
  /// Field of view of FLASER and JSON scans (their lines carry none): beams spread evenly from
  /// -fov/2 to +fov/2, increment fov / (n - 1).
  double fov_rad = 3.14159265358979323846;
  /// Range reported for "no return"; 0 = the largest reading of the log (the SICK convention:
  /// 81.83 m on intel, 81.91 m on fr079, 50 m on aces).
  double range_max_m = 0.0;
  /// FLASER: role of the corrected pose (x y theta); the odom fields always go to odometry.
  /// JSON: role of the pose.
  LogPoseRole pose_role = LogPoseRole::kOdometry;
  /// Laser records whose stamp is at most this much earlier than the previous one are put
  /// back in time order (real logs have such jitter: intel-corrected line 5647 is 0.11 s
  /// early, line 12936 0.86 s); a larger step back is an error. 0 = strict.
  double max_time_jitter_s = 1.0;
};

/// Run times are seconds since the log's first laser record; its absolute stamp is kept in
/// run.info.parameters[kTimeOriginKey] (as exact text), to align relation files.
inline constexpr std::string_view kTimeOriginKey = "time_origin_s";

/// Reads a CARMEN log (gzip or plain). Laser lines (FLASER, ROBOTLASER1) give scans at their
/// ipc timestamp and odometry from their odom fields; ODOM lines are used for odometry only
/// when no laser line carries it. Other lines (PARAM, NEFF, comments, ...) are ignored.
/// Throws IoError("file:line: field: what") for bad numbers, NaN ranges, beam counts that do
/// not match num_readings, laser time going backwards by more than max_time_jitter_s, or a log
/// without laser lines. The number of reordered records is kept in parameters["reordered"].
Run read_carmen_log(const std::filesystem::path& path, const LaserLogOptions& options = {});
Run parse_carmen_log(std::string_view text, const std::string& source,
                     const LaserLogOptions& options = {});

/// Reads the xiaofeng419 JSON (records sorted by stamp). Throws IoError naming the stamp.
Run read_scan_json(const std::filesystem::path& path, const LaserLogOptions& options = {});
Run parse_scan_json(std::string_view text, const std::string& source,
                    const LaserLogOptions& options = {});

/// Any run the tools read: a run folder (read_run), a scan JSON (by its ".json" extension or a
/// leading '{') or else a CARMEN log.
Run read_any_run(const std::filesystem::path& path);

/// One relation of Kümmerle et al.: the pose at t2 in the frame of the pose at t1.
struct LogRelation {
  double t1_s = 0.0;  ///< absolute stamps as in the file
  double t2_s = 0.0;
  Pose2 T_1_2;
};

/// Reads a relations file. Throws IoError for bad numbers or wrong value counts.
std::vector<LogRelation> read_relations(const std::filesystem::path& path);
std::vector<LogRelation> parse_relations(std::string_view text, const std::string& source);

/// The whole content of a file, decompressed when it is gzip (zlib); throws IoError.
std::string read_maybe_gzip(const std::filesystem::path& path);

/// Clips a run's scans to a shorter sensor: readings at or beyond max_range_m become
/// max_range_m ("no return"), and range_max_m is set to it (Kleiner's 4 m Hokuyo).
void clip_laser_range(Run& run, double max_range_m);

}  // namespace rfidslam::io
