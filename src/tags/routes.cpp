#include "rfidslam/tags/routes.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <unordered_map>

namespace rfidslam::tags {
namespace {

std::size_t nearest_tag(const std::vector<TagEstimate>& tags, const Vec2& p) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < tags.size(); ++i) {
    if ((tags[i].position - p).squaredNorm() < (tags[best].position - p).squaredNorm()) best = i;
  }
  return best;
}

using Adjacency = std::vector<std::vector<std::size_t>>;

Adjacency adjacency(const std::vector<TagEstimate>& tags, const std::vector<TagLink>& links) {
  std::unordered_map<TagId, std::size_t> index;
  for (std::size_t i = 0; i < tags.size(); ++i) index[tags[i].tag] = i;
  Adjacency adj(tags.size());
  for (const auto& [a, b] : links) {
    const auto ia = index.find(a);
    const auto ib = index.find(b);
    if (ia == index.end() || ib == index.end() || ia->second == ib->second) continue;
    adj[ia->second].push_back(ib->second);
    adj[ib->second].push_back(ia->second);
  }
  return adj;
}

// Dijkstra from `start`; returns the predecessor of every node (npos when unreached).
std::vector<std::size_t> shortest_paths(const std::vector<TagEstimate>& tags,
                                        const Adjacency& adj,
                                        std::size_t start) {
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::vector<double> dist(tags.size(), std::numeric_limits<double>::infinity());
  std::vector<std::size_t> previous(tags.size(), kNone);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[start] = 0.0;
  queue.push({0.0, start});
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > dist[u]) continue;
    for (const std::size_t v : adj[u]) {
      const double nd = d + (tags[v].position - tags[u].position).norm();
      if (nd < dist[v]) {
        dist[v] = nd;
        previous[v] = u;
        queue.push({nd, v});
      }
    }
  }
  return previous;
}

}  // namespace

std::vector<TagLink> tag_links(const std::vector<TagPassages>& sequences) {
  std::vector<TagLink> links;
  for (const TagPassages& s : sequences) {
    for (std::size_t k = 1; k < s.size(); ++k) {
      if (s[k - 1].tag != s[k].tag) links.emplace_back(s[k - 1].tag, s[k].tag);
    }
  }
  return links;
}

std::optional<Route> route_along_tags(const std::vector<TagEstimate>& tags,
                                      const std::vector<TagLink>& links,
                                      const Vec2& entry,
                                      const Vec2& goal) {
  if (tags.empty()) return std::nullopt;
  const std::size_t start = nearest_tag(tags, entry);
  const std::size_t end = nearest_tag(tags, goal);
  const std::vector<std::size_t> previous = shortest_paths(tags, adjacency(tags, links), start);
  std::vector<std::size_t> path{end};
  while (path.back() != start) {
    const std::size_t p = previous[path.back()];
    if (p == std::numeric_limits<std::size_t>::max()) return std::nullopt;
    path.push_back(p);
  }
  Route route;
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    RouteStep step{tags[*it].tag, tags[*it].position};
    if (std::next(it) != path.rend()) {
      const Vec2 d = tags[*std::next(it)].position - step.position;
      step.distance_m = d.norm();
      step.heading_deg = rad_to_deg(std::atan2(d.y(), d.x()));
      route.length_m += step.distance_m;
    }
    route.steps.push_back(step);
  }
  route.goal_distance_m = (goal - tags[end].position).norm();
  return route;
}

}  // namespace rfidslam::tags
