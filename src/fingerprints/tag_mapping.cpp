// Tag positions from the corrected trajectory and the detections (see tag_mapping.hpp).
#include "rfidslam/fingerprints/tag_mapping.hpp"

#include <map>
#include <stdexcept>
#include <string>

namespace rfidslam::fingerprints {

std::vector<TagEstimate> map_tags(const std::vector<Fingerprint>& raw,
                                  const std::vector<Pose2>& T_world_robot,
                                  const std::vector<Pose2>& T_robot_antennas,
                                  const FingerprintConfig& config) {
  if (raw.size() != T_world_robot.size()) {
    throw std::invalid_argument("map_tags: one pose per fingerprint required");
  }
  struct Sum {
    Vec2 weighted = Vec2::Zero();
    double reads = 0.0;
    std::size_t detections = 0;
  };
  std::map<TagId, Sum> sums;
  const Vec2 along(config.tag_boresight_range_m, 0.0);
  for (std::size_t k = 0; k < raw.size(); ++k) {
    for (std::size_t a = 0; a < raw[k].antennas.size(); ++a) {
      if (!T_robot_antennas.empty() && a >= T_robot_antennas.size()) {
        throw std::invalid_argument("map_tags: antenna " + std::to_string(a) +
                                    " has no mounting pose");
      }
      const Vec2 point = T_robot_antennas.empty()
                             ? T_world_robot[k].translation()
                             : (T_world_robot[k] * T_robot_antennas[a]).act(along);
      for (const TagWeight& e : raw[k].antennas[a]) {
        Sum& s = sums[e.tag];
        s.weighted += e.weight * point;
        s.reads += e.weight;
        ++s.detections;
      }
    }
  }
  std::vector<TagEstimate> out;
  out.reserve(sums.size());
  for (const auto& [tag, s] : sums) {
    out.push_back({tag, s.weighted / s.reads, s.detections, s.reads});
  }
  return out;
}

}  // namespace rfidslam::fingerprints
