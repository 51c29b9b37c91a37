#include "rfidslam/io/tum_io.hpp"

#include <cmath>

#include "rfidslam/core/errors.hpp"
#include "rfidslam/io/atomic_file.hpp"
#include "rfidslam/io/text_reader.hpp"

namespace rfidslam::io {
namespace {

constexpr double kQuaternionNormTolerance = 1e-3;

/// Heading of a unit quaternion: the yaw of its ZYX Euler angles.
double yaw_of_quaternion(double qx, double qy, double qz, double qw) {
  return std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
}

StampedPose parse_tum_line(Tokens& t) {
  StampedPose p;
  p.t_s = t.real("t");
  const double x = t.real("x");
  const double y = t.real("y");
  t.real("z");  // planar: z is dropped
  const double qx = t.real("qx");
  const double qy = t.real("qy");
  const double qz = t.real("qz");
  const double qw = t.real("qw");
  t.finish();
  const double norm = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
  if (std::abs(norm - 1.0) > kQuaternionNormTolerance) {
    t.fail("quaternion", "norm is " + format_real(norm) + ", expected 1");
  }
  p.pose = Pose2(x, y, yaw_of_quaternion(qx, qy, qz, qw));
  return p;
}

}  // namespace

std::vector<StampedPose> parse_tum(std::string_view text, const std::string& source) {
  std::vector<StampedPose> poses;
  LineReader lines(text, source);
  std::string_view line;
  while (lines.next(line)) {
    if (is_blank_or_comment(line)) continue;
    Tokens t(line, source, lines.line_number());
    const StampedPose p = parse_tum_line(t);
    if (!poses.empty() && p.t_s < poses.back().t_s) {
      t.fail("t", "time goes backwards: " + format_real(p.t_s) + " after " +
                      format_real(poses.back().t_s));
    }
    poses.push_back(p);
  }
  return poses;
}

std::vector<StampedPose> read_tum(const std::filesystem::path& path) {
  return parse_tum(read_text_file(path), path.string());
}

std::string format_tum(const std::vector<StampedPose>& poses) {
  std::string out = "# timestamp tx ty tz qx qy qz qw\n";
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const StampedPose& p = poses[i];
    if (!std::isfinite(p.t_s) || !p.pose.vector().allFinite()) {
      throw IoError("<tum>", i + 1, "", "cannot write a non-finite pose");
    }
    const double half = 0.5 * p.pose.yaw();
    for (const double v : {p.t_s, p.pose.x(), p.pose.y(), 0.0, 0.0, 0.0, std::sin(half)}) {
      append_real(out, v);
      out += ' ';
    }
    append_real(out, std::cos(half));
    out += '\n';
  }
  return out;
}

void write_tum(const std::filesystem::path& path, const std::vector<StampedPose>& poses) {
  std::string text;
  try {
    text = format_tum(poses);
  } catch (const IoError& e) {
    throw IoError(path.string() + ": " + e.what());
  }
  write_file_atomic(path, text);
}

}  // namespace rfidslam::io
