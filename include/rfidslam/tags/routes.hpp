// Routes for humans along tags (Kleiner et al. 2006, Sec. VII): the shortest route from an
// entry point to a victim as a list of tag IDs, each with the heading and distance to the next
// tag, which a rescuer with a hand-held reader can follow without a metric map.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "rfidslam/tags/tag_slam.hpp"

namespace rfidslam::tags {

/// Two tags a robot drove between directly: a passable connection.
using TagLink = std::pair<TagId, TagId>;

/// Links between consecutively passed tags of every sequence (both directions implied).
std::vector<TagLink> tag_links(const std::vector<TagPassages>& sequences);

struct RouteStep {
  TagId tag;
  Vec2 position = Vec2::Zero();
  double heading_deg = 0.0;  ///< direction to the next tag, CCW from the map's +x axis
  double distance_m = 0.0;   ///< to the next tag (0 at the last)
};

struct Route {
  std::vector<RouteStep> steps;  ///< from the tag nearest the entry to the one nearest the goal
  double length_m = 0.0;         ///< along the tags
  double goal_distance_m = 0.0;  ///< from the last tag to the goal itself
};

/// Shortest route along linked tags (Dijkstra on estimated tag distances) from the tag nearest
/// `entry` to the tag nearest `goal`; nullopt when no tags or they are not linked.
std::optional<Route> route_along_tags(const std::vector<TagEstimate>& tags,
                                      const std::vector<TagLink>& links,
                                      const Vec2& entry,
                                      const Vec2& goal);

}  // namespace rfidslam::tags
