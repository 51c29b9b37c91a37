// World queries: free components by breadth-first flood fill, exact Euclidean distance
// transform after Felzenszwalb & Huttenlocher, "Distance Transforms of Sampled Functions"
// (Theory of Computing 8, 2012): a lower envelope of parabolas per row, then per column.
#include "rfidslam/world/queries.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "rfidslam/core/errors.hpp"

namespace rfidslam::world {
namespace {

constexpr float kInfF = std::numeric_limits<float>::infinity();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Root of provisional label a, with path halving.
std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t a) {
  while (parent[a] != a) {
    parent[a] = parent[parent[a]];
    a = parent[a];
  }
  return a;
}

/// Labels 4-connected components of cells where `member` is true with two sequential passes
/// (provisional labels merged by union-find, then resolved): cache-friendly on large grids.
/// Labels are 1..n in the row-major order of each component's first cell; returns the size of
/// each component (index = label, sizes[0] = 0).
template <typename Member>
std::vector<std::size_t> label_components(const MapLimits& limits, Member&& member,
                                          std::vector<std::uint32_t>& labels) {
  const auto w = static_cast<std::size_t>(limits.width());
  labels.assign(limits.cell_count(), 0);
  std::vector<std::uint32_t> parent = {0};
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (!member(i)) continue;
    const std::uint32_t left = i % w > 0 ? labels[i - 1] : 0;
    const std::uint32_t up = i >= w ? labels[i - w] : 0;
    if (left == 0 && up == 0) {
      labels[i] = static_cast<std::uint32_t>(parent.size());
      parent.push_back(labels[i]);
    } else if (left == 0 || up == 0) {
      labels[i] = left + up;
    } else {
      const std::uint32_t a = find_root(parent, left);
      const std::uint32_t b = find_root(parent, up);
      parent[std::max(a, b)] = std::min(a, b);  // the older label survives
      labels[i] = std::min(a, b);
    }
  }
  // Final labels in order of first appearance; roots always precede their members.
  std::vector<std::uint32_t> final_label(parent.size(), 0);
  std::vector<std::size_t> sizes = {0};
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] == 0) continue;
    const std::uint32_t root = find_root(parent, labels[i]);
    if (final_label[root] == 0) {
      final_label[root] = static_cast<std::uint32_t>(sizes.size());
      sizes.push_back(0);
    }
    labels[i] = final_label[root];
    ++sizes[labels[i]];
  }
  return sizes;
}

/// 1D squared distance transform of f (in place) with the lower envelope of parabolas.
void edt_1d(std::vector<double>& f, std::vector<double>& d, std::vector<int>& v,
            std::vector<double>& z) {
  const int n = static_cast<int>(f.size());
  d.resize(f.size());
  v.resize(f.size());
  z.resize(f.size() + 1);
  int k = -1;
  for (int q = 0; q < n; ++q) {
    const auto uq = static_cast<std::size_t>(q);
    if (f[uq] == kInf) continue;
    double s = -kInf;
    while (k >= 0) {
      const int p = v[static_cast<std::size_t>(k)];
      const auto up = static_cast<std::size_t>(p);
      s = ((f[uq] + double(q) * q) - (f[up] + double(p) * p)) / (2.0 * (q - p));
      if (s > z[static_cast<std::size_t>(k)]) break;
      --k;
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = k == 0 ? -kInf : s;
    z[static_cast<std::size_t>(k) + 1] = kInf;
  }
  if (k < 0) {
    std::fill(d.begin(), d.end(), kInf);
  } else {
    int j = 0;
    for (int q = 0; q < n; ++q) {
      while (z[static_cast<std::size_t>(j) + 1] < q) ++j;
      const int p = v[static_cast<std::size_t>(j)];
      d[static_cast<std::size_t>(q)] = double(q - p) * (q - p) + f[static_cast<std::size_t>(p)];
    }
  }
  f.swap(d);
}

/// Transpose: a grid of w columns and h rows (row-major) becomes h
/// columns and w rows, in 32 x 32 tiles for the cache.
std::vector<double> transpose(const std::vector<double>& in, std::size_t w, std::size_t h) {
  constexpr std::size_t kTile = 32;
  std::vector<double> out(in.size());
  for (std::size_t y0 = 0; y0 < h; y0 += kTile) {
    for (std::size_t x0 = 0; x0 < w; x0 += kTile) {
      for (std::size_t y = y0; y < std::min(h, y0 + kTile); ++y) {
        for (std::size_t x = x0; x < std::min(w, x0 + kTile); ++x) out[x * h + y] = in[y * w + x];
      }
    }
  }
  return out;
}

}  // namespace

bool is_drivable(const World& world, const Vec2& p) {
  const std::optional<Material> m = world.materials.get(world.materials.limits().cell_of(p));
  return m && *m == Material::kFree;
}

std::size_t free_cell_count(const World& world) {
  const auto& cells = world.materials.data();
  return static_cast<std::size_t>(std::count(cells.begin(), cells.end(), Material::kFree));
}

Components label_components(const GridMap<std::uint8_t>& mask) {
  Components out;
  std::vector<std::uint32_t> labels;
  out.sizes = label_components(
      mask.limits(), [&mask](std::size_t i) { return mask.data()[i] != 0; }, labels);
  out.labels = GridMap<std::uint32_t>(mask.limits(), 0);
  out.labels.data() = std::move(labels);
  return out;
}

GridMap<std::uint8_t> largest_free_component(const World& world) {
  const MapLimits& limits = world.materials.limits();
  const auto& cells = world.materials.data();
  std::vector<std::uint32_t> labels;
  const std::vector<std::size_t> sizes = label_components(
      limits, [&cells](std::size_t i) { return cells[i] == Material::kFree; }, labels);
  GridMap<std::uint8_t> mask(limits, 0);
  if (sizes.size() < 2) return mask;
  const auto best = static_cast<std::uint32_t>(
      std::max_element(sizes.begin() + 1, sizes.end()) - sizes.begin());
  for (std::size_t i = 0; i < labels.size(); ++i) mask.data()[i] = labels[i] == best ? 1 : 0;
  return mask;
}

double free_area_m2(const World& world) {
  const GridMap<std::uint8_t> mask = largest_free_component(world);
  const auto n = static_cast<double>(std::count(mask.data().begin(), mask.data().end(), 1));
  const double res = world.materials.limits().resolution_m();
  return n * res * res;
}

GridMap<float> distance_to_mask(const GridMap<std::uint8_t>& mask) {
  const MapLimits& limits = mask.limits();
  const auto w = static_cast<std::size_t>(limits.width());
  const auto h = static_cast<std::size_t>(limits.height());
  std::vector<double> squared(limits.cell_count());
  for (std::size_t i = 0; i < squared.size(); ++i) squared[i] = mask.data()[i] ? 0.0 : kInf;
  std::vector<double> f, d, z;
  std::vector<int> v;
  for (std::size_t y = 0; y < h; ++y) {  // rows
    f.assign(squared.begin() + static_cast<std::ptrdiff_t>(y * w),
             squared.begin() + static_cast<std::ptrdiff_t>((y + 1) * w));
    edt_1d(f, d, v, z);
    std::copy(f.begin(), f.end(), squared.begin() + static_cast<std::ptrdiff_t>(y * w));
  }
  // Columns as rows of the transposed grid: sequential memory instead of a stride of w.
  std::vector<double> transposed = transpose(squared, w, h);
  for (std::size_t x = 0; x < w; ++x) {
    f.assign(transposed.begin() + static_cast<std::ptrdiff_t>(x * h),
             transposed.begin() + static_cast<std::ptrdiff_t>((x + 1) * h));
    edt_1d(f, d, v, z);
    std::copy(f.begin(), f.end(), transposed.begin() + static_cast<std::ptrdiff_t>(x * h));
  }
  squared = transpose(transposed, h, w);
  GridMap<float> out(limits, kInfF);
  const double res = limits.resolution_m();
  for (std::size_t i = 0; i < squared.size(); ++i) {
    out.data()[i] = squared[i] == kInf ? kInfF : static_cast<float>(std::sqrt(squared[i]) * res);
  }
  return out;
}

GridMap<float> obstacle_distance(const World& world) {
  GridMap<std::uint8_t> mask(world.materials.limits(), 0);
  const auto& cells = world.materials.data();
  for (std::size_t i = 0; i < cells.size(); ++i) mask.data()[i] = cells[i] != Material::kFree;
  return distance_to_mask(mask);
}

WorldSummary summarize(const World& world) {
  const MapLimits& L = world.materials.limits();
  const double cell_m2 = L.resolution_m() * L.resolution_m();
  WorldSummary s;
  s.width = L.width();
  s.height = L.height();
  s.resolution_m = L.resolution_m();
  s.extent_m2 = double(L.cell_count()) * cell_m2;
  s.free_area_m2 = free_area_m2(world);
  for (std::size_t i = 0; i < world.materials.data().size(); ++i) {
    const auto code = static_cast<std::size_t>(world.materials.data()[i]);
    if (code < s.material_cells.size()) ++s.material_cells[code];
    const bool slip = i < world.slip.data().size() && world.slip.data()[i] != 0;
    if (slip && world.materials.data()[i] == Material::kFree) s.slip_area_m2 += cell_m2;
  }
  s.all_free_m2 = double(s.material_cells[0]) * cell_m2;
  s.uhf_tags = world.uhf_tags.size();
  s.hf_tags = world.hf_tags.size();
  s.victims = world.victims.size();
  return s;
}

void TraversalCostConfig::validate() const {
  std::string bad;
  if (!(robot_radius_m >= 0.0) || !std::isfinite(robot_radius_m)) bad += " robot_radius_m";
  if (!(comfort_m >= 0.0) || !std::isfinite(comfort_m)) bad += " comfort_m";
  if (!(near_wall_cost >= 0.0) || !std::isfinite(near_wall_cost)) bad += " near_wall_cost";
  if (!bad.empty()) throw ConfigError("TraversalCostConfig: must be finite and >= 0:" + bad);
}

GridMap<float> traversal_cost(const World& world, const TraversalCostConfig& config) {
  config.validate();
  GridMap<float> cost = obstacle_distance(world);
  for (float& c : cost.data()) {
    const double dist = c;
    if (dist < config.robot_radius_m) {
      c = kInfF;
    } else if (config.comfort_m > 0.0 && dist < config.robot_radius_m + config.comfort_m) {
      const double fade = 1.0 - (dist - config.robot_radius_m) / config.comfort_m;
      c = static_cast<float>(1.0 + config.near_wall_cost * fade);
    } else {
      c = 1.0f;
    }
  }
  return cost;
}

}  // namespace rfidslam::world
