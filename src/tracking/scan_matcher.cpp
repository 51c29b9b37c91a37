#include "rfidslam/tracking/scan_matcher.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "rfidslam/core/errors.hpp"

namespace rfidslam::tracking {
namespace {

// Points whose likelihood at the correlative pose is below this are left out of the
// refinement (about 2.1 sigma from the nearest map point).
constexpr double kInlierLikelihood = 0.1;

// The lattice of the correlative search: yaw steps and whole-cell translation offsets.
struct SearchLattice {
  double angle_step_rad = 0.0;
  int angle_steps = 0;   // yaw = guess + k * step, |k| <= angle_steps
  int linear_cells = 0;  // offsets -linear_cells .. +linear_cells in x and y
};

SearchLattice make_lattice(const std::vector<Vec2>& points, const ScanMatcherConfig& config) {
  double r = 0.0;
  for (const Vec2& p : points) r = std::max(r, p.norm());
  r = std::clamp(r, 1.0, 10.0);
  const double res = config.resolution_m;
  // Olson's step: the farthest point moves by about one cell per yaw step.
  const double step = std::clamp(std::acos(1.0 - res * res / (2.0 * r * r)), deg_to_rad(0.1),
                                 deg_to_rad(1.0));
  SearchLattice lattice;
  lattice.angle_steps = static_cast<int>(std::ceil(config.search_angular_rad / step - 1e-9));
  lattice.angle_step_rad = lattice.angle_steps > 0 ? config.search_angular_rad / lattice.angle_steps : 0.0;
  lattice.linear_cells = static_cast<int>(std::ceil(config.search_linear_m / res - 1e-9));
  return lattice;
}

// At most `count` of the points, evenly strided over the scan.
std::vector<Vec2> strided(const std::vector<Vec2>& points, std::size_t count) {
  if (points.size() <= count || count == 0) return points;
  std::vector<Vec2> out;
  out.reserve(count);
  const double step = static_cast<double>(points.size()) / static_cast<double>(count);
  for (std::size_t i = 0; i < count; ++i) out.push_back(points[static_cast<std::size_t>(static_cast<double>(i) * step)]);
  return out;
}

// A pose's action with its sine and cosine computed once (Pose2::act recomputes them).
struct FastTransform {
  explicit FastTransform(const Pose2& T)
      : c(std::cos(T.yaw())), s(std::sin(T.yaw())), t(T.translation()) {}
  Vec2 operator()(const Vec2& p) const { return {c * p.x() - s * p.y() + t.x(), s * p.x() + c * p.y() + t.y()}; }
  double c;
  double s;
  Vec2 t;
};

constexpr double kSectorsPerRad = kNormalSectors / (2.0 * kPi);

// The sector 0..7 of a direction given in sectors (angle x kSectorsPerRad): sector 0 starts at
// -pi, as wrap_angle's range does.
int normal_sector(double angle_sectors) {
  return (static_cast<int>(std::floor(angle_sectors)) + kNormalSectors / 2) & (kNormalSectors - 1);
}

// Per sector, the bits of the sectors at most `sectors_apart` from it (all from 4 on).
std::array<std::uint8_t, kNormalSectors> sector_masks(int sectors_apart) {
  std::array<std::uint8_t, kNormalSectors> masks{};
  for (int s = 0; s < kNormalSectors; ++s) {
    unsigned bits = 0;
    for (int k = -sectors_apart; k <= sectors_apart; ++k) {
      bits |= 1u << ((s + k + 2 * kNormalSectors) % kNormalSectors);
    }
    masks[static_cast<std::size_t>(s)] = sectors_apart >= kNormalSectors / 2
                                             ? LikelihoodField::kAllNormalSectors
                                             : static_cast<std::uint8_t>(bits);
  }
  return masks;
}

// A scan's points (robot frame) with the direction of each one's surface normal (robot frame,
// NaN: unknown): at a pose's yaw, the normal sectors whose map cells it may match
// (ScanMatcherConfig::normal_angle_limit_rad).
struct ViewedPoints {
  ViewedPoints(std::vector<Vec2> p, std::vector<double> normals_rad, int sectors_apart)
      : points(std::move(p)), normals(std::move(normals_rad)), apart(sectors_apart),
        masks(sector_masks(sectors_apart)) {
    if (apart >= kNormalSectors / 2) normals.clear();  // every sector matches
    for (double& n : normals) n *= kSectorsPerRad;
  }
  std::uint8_t compatible(std::size_t i, double yaw) const {
    if (normals.empty() || std::isnan(normals[i])) return LikelihoodField::kAllNormalSectors;
    return masks[static_cast<std::size_t>(normal_sector(normals[i] + yaw * kSectorsPerRad))];
  }
  std::vector<Vec2> points;
  std::vector<double> normals;  // in sectors (radians x kSectorsPerRad)
  int apart = kNormalSectors / 2;
  std::array<std::uint8_t, kNormalSectors> masks;
};

// The points with their normals when the config compares them (normal_angle_limit_rad < pi).
ViewedPoints viewed(const std::vector<Vec2>& points, const ScanMatcherConfig& config) {
  const int apart = normal_sectors_apart(config);
  if (apart >= kNormalSectors / 2) return {points, {}, apart};
  return {points, surface_normals(points), apart};
}

// At most `count` of the points, evenly strided as strided() does, with their normals.
ViewedPoints strided(const ViewedPoints& view, std::size_t count) {
  ViewedPoints out{strided(view.points, count), {}, view.apart};
  if (view.normals.empty()) return out;
  if (view.points.size() <= count || count == 0) return view;
  const double step = static_cast<double>(view.points.size()) / static_cast<double>(count);
  for (std::size_t i = 0; i < count; ++i) {
    out.normals.push_back(view.normals[static_cast<std::size_t>(static_cast<double>(i) * step)]);
  }
  return out;
}

// Cells of the points rotated by yaw and placed at `translation` (offset (0, 0) of the lattice),
// with the normal sectors each may match at that yaw (empty: all).
struct RotatedPoints {
  std::vector<CellIndex> cells;
  std::vector<std::uint8_t> compatible;
};

RotatedPoints rotated_cells(const LikelihoodField& field, const ViewedPoints& view, double yaw,
                            const Vec2& translation) {
  const FastTransform T(Pose2(translation, yaw));
  RotatedPoints out;
  out.cells.reserve(view.points.size());
  for (const Vec2& p : view.points) out.cells.push_back(field.limits().cell_of(T(p)));
  if (view.normals.empty()) return out;  // every cell matches: compatible stays empty
  out.compatible.reserve(view.points.size());
  for (std::size_t i = 0; i < view.points.size(); ++i) {
    out.compatible.push_back(view.compatible(i, yaw));
  }
  return out;
}

double fine_score(const LikelihoodField& field, const RotatedPoints& r, int ox, int oy) {
  double sum = 0.0;
  if (r.compatible.empty()) {
    for (const CellIndex& c : r.cells) sum += field.cell(c.x + ox, c.y + oy);
  } else {
    for (std::size_t i = 0; i < r.cells.size(); ++i) {
      sum += field.cell(r.cells[i].x + ox, r.cells[i].y + oy, r.compatible[i]);
    }
  }
  return sum / static_cast<double>(r.cells.size());
}

// The bound ignores the normal sectors: a cell that a sector hides only scores lower.
double coarse_score(const LikelihoodField& field, const RotatedPoints& r, int ox, int oy) {
  double sum = 0.0;
  for (const CellIndex& c : r.cells) sum += field.coarse_cell(c.x + ox, c.y + oy);
  return sum / static_cast<double>(r.cells.size());
}

Pose2 lattice_pose(const Pose2& guess, double yaw, int ox, int oy, double res) {
  return {guess.translation() + res * Vec2(ox, oy), yaw};
}

struct SearchResult {
  Pose2 pose;
  double score = 0.0;
  bool on_edge = false;  // best pose on the window's edge (the optimum may lie outside)
};

struct Candidate {
  double score = 0.0;
  int angle = 0;
  int ox = 0;
  int oy = 0;
};

// Gauss-Newton on r_i = 1 - M(T p_i) (Hector SLAM): returns the refined pose, the Hessian
// approximation H = sum g_i^T g_i and the final cost sum r_i^2.
struct Refinement {
  Pose2 pose;
  Mat3 H = Mat3::Zero();
  double cost = 0.0;
  int iterations = 0;
};

Refinement evaluate(const LikelihoodField& field, const ViewedPoints& view, const Pose2& T,
                    Vec3* gradient_sum) {
  Refinement out{.pose = T};
  Vec3 b = Vec3::Zero();
  const FastTransform F(T);
  const double c = F.c;
  const double s = F.s;
  for (std::size_t i = 0; i < view.points.size(); ++i) {
    const Vec2& p = view.points[i];
    Vec2 grad;
    const double m = field.interpolate(F(p), view.compatible(i, T.yaw()), &grad);
    const double r = 1.0 - m;
    // dq/dyaw = dR/dyaw p
    const Vec2 dq_dyaw(-s * p.x() - c * p.y(), c * p.x() - s * p.y());
    const Vec3 g(grad.x(), grad.y(), grad.dot(dq_dyaw));
    out.H += g * g.transpose();
    b += g * r;
    out.cost += r * r;
  }
  if (gradient_sum != nullptr) *gradient_sum = b;
  return out;
}

// The cost sum r_i^2 alone (line search), without the Jacobians.
double cost_at(const LikelihoodField& field, const ViewedPoints& view, const Pose2& T) {
  const FastTransform F(T);
  double cost = 0.0;
  for (std::size_t i = 0; i < view.points.size(); ++i) {
    const double r = 1.0 - field.interpolate(F(view.points[i]), view.compatible(i, T.yaw()));
    cost += r * r;
  }
  return cost;
}

Refinement refine(const LikelihoodField& field, const ViewedPoints& points, const Pose2& start,
                  int max_iterations) {
  Vec3 b;
  Refinement current = evaluate(field, points, start, &b);
  for (int it = 0; it < max_iterations; ++it) {
    Mat3 A = current.H;
    A.diagonal() += 1e-6 * Vec3::Ones() + 1e-3 * current.H.diagonal();  // light damping
    Vec3 step = A.ldlt().solve(b);
    if (!step.allFinite()) break;
    // Backtracking: halve the step until the cost falls (bilinear fields are only piecewise
    // smooth, so a full Gauss-Newton step may overshoot). Only the cost is evaluated here.
    bool improved = false;
    Pose2 next;
    for (int halving = 0; halving < 5; ++halving) {
      next = Pose2(current.pose.translation() + step.head<2>(), current.pose.yaw() + step.z());
      if (cost_at(field, points, next) < current.cost) {
        improved = true;
        break;
      }
      step *= 0.5;
    }
    if (!improved) break;
    const double previous_cost = current.cost;
    current = evaluate(field, points, next, &b);
    current.iterations = it + 1;
    if (previous_cost - current.cost < 1e-4 * previous_cost) break;  // no real progress
    // Converged: the step is far below the field's resolution.
    if (step.head<2>().norm() < 1e-3 && std::abs(step.z()) < 1e-4) break;
  }
  return current;
}

// The information per unit of cost sum r_i^2 of the refined points: the whole scan's points
// (each refined point stands for point_weight of them: the refinement may use a strided subset)
// over the residual variance of the likelihood at the refined pose (`points` inliers).
double information_per_cost(const Refinement& r, std::size_t points, double point_weight) {
  const double dof = std::max(1.0, static_cast<double>(points) - 3.0);
  const double sigma2 = std::max(r.cost / dof, 1e-4);
  return point_weight / sigma2;
}

// The Gauss-Newton covariance (inverse Hessian of the cost) at the refined pose.
Cov3 hessian_covariance(const Refinement& r, double information) {
  Mat3 H = information * r.H;
  H.diagonal() += 1e-9 * Vec3::Ones();
  Cov3 cov = H.ldlt().solve(Mat3::Identity());
  symmetrize(cov);
  return cov;
}

// The match's covariance: the Hessian's, or its cover with the lattice's (lattice_covariance,
// when ScanMatcherConfig::cover_with_lattice), scaled, plus the floors.
Cov3 match_covariance(const Cov3& hessian, const std::optional<Cov3>& lattice,
                      const ScanMatcherConfig& config) {
  Cov3 cov = config.covariance_scale * (lattice ? covering(hessian, *lattice) : hessian);
  cov.diagonal() += Vec3(config.min_sigma_xy_m * config.min_sigma_xy_m,
                         config.min_sigma_xy_m * config.min_sigma_xy_m,
                         config.min_sigma_yaw_rad * config.min_sigma_yaw_rad);
  symmetrize(cov);
  return cov;
}

}  // namespace

std::uint8_t normal_sector_bit(double angle_rad) {
  if (!std::isfinite(angle_rad)) throw std::invalid_argument("normal_sector_bit: angle not finite");
  return static_cast<std::uint8_t>(1u << normal_sector(wrap_angle(angle_rad) * kSectorsPerRad));
}

std::uint8_t compatible_normal_sectors(double angle_rad, int sectors_apart) {
  if (!std::isfinite(angle_rad)) {
    throw std::invalid_argument("compatible_normal_sectors: angle not finite");
  }
  const int sector = normal_sector(wrap_angle(angle_rad) * kSectorsPerRad);
  return sector_masks(sectors_apart)[static_cast<std::size_t>(sector)];
}

std::vector<double> surface_normals(const std::vector<Vec2>& points_robot) {
  constexpr int kNeighbours = 4;          // on each side, in scan order
  constexpr double kNeighbourhoodM = 0.15;  // farther points belong to another surface
  std::vector<double> out(points_robot.size(), std::numeric_limits<double>::quiet_NaN());
  const auto n = static_cast<int>(points_robot.size());
  for (int i = 0; i < n; ++i) {
    const Vec2& p = points_robot[static_cast<std::size_t>(i)];
    // The farthest neighbour on each side that is still on p's surface (or p itself).
    const auto reach = [&](int direction) {
      Vec2 end = p;
      for (int k = 1; k <= kNeighbours; ++k) {
        const int j = i + direction * k;
        if (j < 0 || j >= n) break;
        const Vec2& q = points_robot[static_cast<std::size_t>(j)];
        if ((q - p).norm() > kNeighbourhoodM) break;
        end = q;
      }
      return end;
    };
    const Vec2 tangent = reach(1) - reach(-1);
    if (tangent.norm() < 1e-6) continue;  // an isolated point: no normal
    Vec2 normal(-tangent.y(), tangent.x());
    if (normal.dot(-p) < 0.0) normal = -normal;  // towards the robot
    out[static_cast<std::size_t>(i)] = std::atan2(normal.y(), normal.x());
  }
  return out;
}

int normal_sectors_apart(const ScanMatcherConfig& config) {
  const long apart = std::lround(config.normal_angle_limit_rad / (2.0 * kPi / kNormalSectors));
  return static_cast<int>(std::clamp(apart, 0L, static_cast<long>(kNormalSectors / 2)));
}

void ScanMatcherConfig::validate() const {
  const auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) throw ConfigError(std::string("ScanMatcherConfig.") + name + " must be positive");
  };
  positive(resolution_m, "resolution_m");
  positive(likelihood_sigma_m, "likelihood_sigma_m");
  positive(point_spacing_m, "point_spacing_m");
  if (!(match_range_margin_m >= 0.0)) throw ConfigError("ScanMatcherConfig.match_range_margin_m must be >= 0");
  positive(covariance_scale, "covariance_scale");
  positive(max_point_range_m, "max_point_range_m");
  if (window_keyframes < 1) throw ConfigError("ScanMatcherConfig.window_keyframes must be >= 1");
  if (max_search_points < 3) throw ConfigError("ScanMatcherConfig.max_search_points must be >= 3");
  if (max_refine_points < 3) throw ConfigError("ScanMatcherConfig.max_refine_points must be >= 3");
  if (!(keyframe_distance_m >= 0.0)) throw ConfigError("ScanMatcherConfig.keyframe_distance_m must be >= 0");
  if (!(keyframe_angle_rad >= 0.0)) throw ConfigError("ScanMatcherConfig.keyframe_angle_rad must be >= 0");
  if (!(search_linear_m >= 0.0) || search_linear_m > 5.0) {
    throw ConfigError("ScanMatcherConfig.search_linear_m must lie in [0, 5] m");
  }
  if (!(search_angular_rad >= 0.0) || search_angular_rad > kPi) {
    throw ConfigError("ScanMatcherConfig.search_angular_rad must lie in [0, pi]");
  }
  if (coarse_factor < 1 || coarse_factor > 64) throw ConfigError("ScanMatcherConfig.coarse_factor must lie in [1, 64]");
  if (!(min_range_m >= 0.0)) throw ConfigError("ScanMatcherConfig.min_range_m must be >= 0");
  if (!(max_range_m >= 0.0)) throw ConfigError("ScanMatcherConfig.max_range_m must be >= 0 (0 = scan's)");
  if (!(max_far_fraction >= 0.0 && max_far_fraction <= 1.0)) {
    throw ConfigError("ScanMatcherConfig.max_far_fraction must lie in [0, 1]");
  }
  if (max_iterations < 0) throw ConfigError("ScanMatcherConfig.max_iterations must be >= 0");
  if (!(min_score >= 0.0 && min_score <= 1.0)) throw ConfigError("ScanMatcherConfig.min_score must lie in [0, 1]");
  if (!(normal_angle_limit_rad >= 0.0 && normal_angle_limit_rad <= kPi)) {
    throw ConfigError("ScanMatcherConfig.normal_angle_limit_rad must lie in [0, pi]");
  }
  if (!(min_sigma_xy_m >= 0.0) || !(min_sigma_yaw_rad >= 0.0)) {
    throw ConfigError("ScanMatcherConfig.min_sigma_* must be >= 0");
  }
}

ScanPoints scan_points(const LaserScan& scan, const Pose2& T_robot_laser,
                       const ScanMatcherConfig& config) {
  if (!(scan.angle_increment_rad > 0.0) || !std::isfinite(scan.angle_min_rad)) {
    throw std::invalid_argument("scan at t = " + std::to_string(scan.t_s) +
                                " s: angle increment must be positive and angles finite");
  }
  const double limit = config.max_range_m > 0.0 && config.max_range_m < scan.range_max_m
                           ? config.max_range_m
                           : scan.range_max_m;
  ScanPoints out;
  out.range_limit_m = limit;
  out.beams = scan.ranges_m.size();
  out.points.reserve(scan.ranges_m.size());
  const FastTransform T(T_robot_laser);
  // Beam directions by rotating the previous one (one sincos per scan, not per beam);
  // re-anchored every 64 beams so that rounding cannot accumulate.
  const double c_inc = std::cos(scan.angle_increment_rad);
  const double s_inc = std::sin(scan.angle_increment_rad);
  double c = 1.0;
  double s = 0.0;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    if (i % 64 == 0) {
      const double a = scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
      c = std::cos(a);
      s = std::sin(a);
    } else {
      const double c_next = c * c_inc - s * s_inc;
      s = s * c_inc + c * s_inc;
      c = c_next;
    }
    const double r = scan.ranges_m[i];
    if (std::isnan(r)) {
      throw std::invalid_argument("scan at t = " + std::to_string(scan.t_s) + " s: beam " +
                                  std::to_string(i) + ": range is NaN");
    }
    if (r >= limit - 1e-6 || !(limit > 0.0)) {
      ++out.far_beams;
      continue;
    }
    if (r < config.min_range_m || r > config.max_point_range_m) continue;
    const Vec2 p = T(Vec2(r * c, r * s));
    if (!out.points.empty() && (p - out.points.back()).norm() < config.point_spacing_m) continue;
    out.points.push_back(p);
    out.max_point_range_m = std::max(out.max_point_range_m, r);
  }
  return out;
}

std::vector<Vec2> ScanPoints::points_within(double range_m, const Pose2& T_robot_laser) const {
  if (!(range_m < max_point_range_m)) return points;
  std::vector<Vec2> out;
  out.reserve(points.size());
  const double r2 = range_m * range_m;
  for (const Vec2& p : points) {
    if ((p - T_robot_laser.translation()).squaredNorm() < r2) out.push_back(p);
  }
  return out;
}

LikelihoodField::LikelihoodField(const std::vector<Vec2>& points_world, double resolution_m,
                                 double sigma_m, double margin_m, int coarse_factor,
                                 const std::vector<std::uint8_t>& normal_bits)
    : coarse_factor_(std::max(1, coarse_factor)) {
  if (!normal_bits.empty() && normal_bits.size() != points_world.size()) {
    throw std::invalid_argument("LikelihoodField: " + std::to_string(normal_bits.size()) +
                                " normal sectors for " + std::to_string(points_world.size()) +
                                " points");
  }
  Vec2 lo = Vec2::Zero();
  Vec2 hi = Vec2::Zero();
  if (!points_world.empty()) {
    lo = hi = points_world.front();
    for (const Vec2& p : points_world) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  lo -= Vec2::Constant(margin_m);
  hi += Vec2::Constant(margin_m);
  const int width = static_cast<int>(std::ceil((hi.x() - lo.x()) / resolution_m)) + 1;
  const int height = static_cast<int>(std::ceil((hi.y() - lo.y()) / resolution_m)) + 1;
  const MapLimits limits(resolution_m, lo, width, height);
  origin_x_ = lo.x();
  origin_y_ = lo.y();
  inv_resolution_ = 1.0 / resolution_m;
  // Squared distance to the nearest point within the kernel radius, then the Gaussian of it.
  const double radius = 3.0 * sigma_m;
  const int radius_cells = static_cast<int>(std::ceil(radius / resolution_m));
  GridMap<float> d2(limits, std::numeric_limits<float>::infinity());
  const bool with_normals = !normal_bits.empty();
  if (with_normals) normal_bits_.assign(limits.cell_count(), kAllNormalSectors);
  std::vector<std::uint8_t> seen(limits.cell_count(), 0);
  for (std::size_t k = 0; k < points_world.size(); ++k) {
    const Vec2& p = points_world[k];
    const std::uint8_t bit = with_normals ? normal_bits[k] : kAllNormalSectors;
    const CellIndex c = limits.cell_of(p);
    if (!limits.contains(c) || seen[limits.linear(c)] != 0) continue;  // one point per cell
    seen[limits.linear(c)] = 1;
    for (int y = std::max(0, c.y - radius_cells); y <= std::min(height - 1, c.y + radius_cells); ++y) {
      for (int x = std::max(0, c.x - radius_cells); x <= std::min(width - 1, c.x + radius_cells); ++x) {
        const Vec2 d = limits.center_of({x, y}) - p;
        const auto distance2 = static_cast<float>(d.squaredNorm());
        float& cell = d2.at({x, y});
        if (distance2 < cell) {
          cell = distance2;
          if (with_normals) normal_bits_[limits.linear({x, y})] = bit;
        }
      }
    }
  }
  fine_ = GridMap<float>(limits, 0.0f);
  const double inv = 1.0 / (2.0 * sigma_m * sigma_m);
  const double cutoff = radius * radius;
  for (std::size_t i = 0; i < limits.cell_count(); ++i) {
    const double v = d2.data()[i];
    fine_.data()[i] = v <= cutoff ? static_cast<float>(std::exp(-v * inv)) : 0.0f;
  }
  // Max-pooling over [x, x + f) x [y, y + f), separably.
  GridMap<float> rows(limits, 0.0f);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      float m = 0.0f;
      for (int i = 0; i < coarse_factor_ && x + i < width; ++i) m = std::max(m, fine_.at({x + i, y}));
      rows.at({x, y}) = m;
    }
  }
  coarse_ = GridMap<float>(limits, 0.0f);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      float m = 0.0f;
      for (int j = 0; j < coarse_factor_ && y + j < height; ++j) m = std::max(m, rows.at({x, y + j}));
      coarse_.at({x, y}) = m;
    }
  }
}

float LikelihoodField::coarse_cell_outside(int x, int y) const {
  // Windows reaching left of or below the grid: the bound over the part inside.
  if (x >= coarse_.width() || y >= coarse_.height()) return 0.0f;
  const int f = coarse_factor_;
  if (x <= -f || y <= -f) return 0.0f;
  float m = 0.0f;
  for (int j = std::max(0, y); j < y + f && j < fine_.height(); ++j) {
    for (int i = std::max(0, x); i < x + f && i < fine_.width(); ++i) m = std::max(m, fine_.at({i, j}));
  }
  return m;
}

std::pair<Pose2, double> correlative_search_brute_force(const LikelihoodField& field,
                                                        const std::vector<Vec2>& points_robot,
                                                        const Pose2& guess,
                                                        const ScanMatcherConfig& config) {
  if (points_robot.empty()) return {guess, 0.0};
  const SearchLattice lattice = make_lattice(points_robot, config);
  const double res = field.limits().resolution_m();
  const ViewedPoints view = viewed(points_robot, config);
  Pose2 best_pose = guess;
  double best = -1.0;
  for (int k = -lattice.angle_steps; k <= lattice.angle_steps; ++k) {
    const double yaw = guess.yaw() + k * lattice.angle_step_rad;
    const RotatedPoints cells = rotated_cells(field, view, yaw, guess.translation());
    for (int oy = -lattice.linear_cells; oy <= lattice.linear_cells; ++oy) {
      for (int ox = -lattice.linear_cells; ox <= lattice.linear_cells; ++ox) {
        const double s = fine_score(field, cells, ox, oy);
        if (s > best) {
          best = s;
          best_pose = lattice_pose(guess, yaw, ox, oy, res);
        }
      }
    }
  }
  return {best_pose, best};
}

Cov3 covering(const Cov3& a, const Cov3& b) {
  const Eigen::SelfAdjointEigenSolver<Mat3> ea(a);
  const Vec3 root = ea.eigenvalues().cwiseMax(1e-18).cwiseSqrt();
  const Mat3 to_a = ea.eigenvectors() * root.asDiagonal();  // a = to_a to_a^T
  const Mat3 from_a = root.cwiseInverse().asDiagonal() * ea.eigenvectors().transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> eb(from_a * b * from_a.transpose());
  const Vec3 raised = eb.eigenvalues().cwiseMax(1.0);
  Cov3 cov = to_a * eb.eigenvectors() * raised.asDiagonal() * eb.eigenvectors().transpose() *
             to_a.transpose();
  symmetrize(cov);
  return cov;
}

namespace {

Cov3 lattice_covariance_of(const LikelihoodField& field, const ViewedPoints& view,
                           const Pose2& guess, const ScanMatcherConfig& config,
                           double information_per_cost) {
  if (view.points.empty()) return Cov3::Zero();
  const SearchLattice lattice = make_lattice(view.points, config);
  const double res = field.limits().resolution_m();
  const int w = lattice.linear_cells;
  std::vector<std::pair<Vec3, double>> nodes;  // offset from the guess, cost
  nodes.reserve(static_cast<std::size_t>((2 * lattice.angle_steps + 1) * (2 * w + 1) * (2 * w + 1)));
  double lowest = std::numeric_limits<double>::infinity();
  for (int k = -lattice.angle_steps; k <= lattice.angle_steps; ++k) {
    for (int oy = -w; oy <= w; ++oy) {
      for (int ox = -w; ox <= w; ++ox) {
        const Vec3 offset(ox * res, oy * res, k * lattice.angle_step_rad);
        const Pose2 T(guess.translation() + offset.head<2>(), guess.yaw() + offset.z());
        nodes.emplace_back(offset, cost_at(field, view, T));
        lowest = std::min(lowest, nodes.back().second);
      }
    }
  }
  // p(T) proportional to exp(-information / 2 (cost(T) - lowest cost)), normalised over the lattice.
  double sum = 0.0;
  Vec3 mean = Vec3::Zero();
  Mat3 second = Mat3::Zero();
  for (const auto& [offset, cost] : nodes) {
    const double p = std::exp(-0.5 * information_per_cost * (cost - lowest));
    sum += p;
    mean += p * offset;
    second += p * offset * offset.transpose();
  }
  mean /= sum;
  Cov3 cov = second / sum - mean * mean.transpose();
  symmetrize(cov);
  return cov;
}

}  // namespace

Cov3 lattice_covariance(const LikelihoodField& field, const std::vector<Vec2>& points_robot,
                        const Pose2& guess, const ScanMatcherConfig& config,
                        double information_per_cost) {
  return lattice_covariance_of(field, viewed(points_robot, config), guess, config,
                               information_per_cost);
}

namespace {

SearchResult search(const LikelihoodField& field, const ViewedPoints& view, const Pose2& guess,
                    const ScanMatcherConfig& config) {
  if (view.points.empty()) return {guess, 0.0, false};
  const SearchLattice lattice = make_lattice(view.points, config);
  const double res = field.limits().resolution_m();
  const int f = field.coarse_factor();
  const int w = lattice.linear_cells;
  std::vector<RotatedPoints> cells_per_angle;
  std::vector<Candidate> coarse;
  for (int k = -lattice.angle_steps; k <= lattice.angle_steps; ++k) {
    const double yaw = guess.yaw() + k * lattice.angle_step_rad;
    cells_per_angle.push_back(rotated_cells(field, view, yaw, guess.translation()));
    const int angle = static_cast<int>(cells_per_angle.size()) - 1;
    for (int oy = -w; oy <= w; oy += f) {
      for (int ox = -w; ox <= w; ox += f) {
        coarse.push_back({coarse_score(field, cells_per_angle.back(), ox, oy), angle, ox, oy});
      }
    }
  }
  std::sort(coarse.begin(), coarse.end(),
            [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  // Branch and bound: a coarse score bounds its f x f children, so stop at the first coarse
  // candidate that cannot beat the best fine score found.
  Candidate best{.score = -1.0};
  for (const Candidate& c : coarse) {
    if (c.score <= best.score) break;
    for (int j = 0; j < f && c.oy + j <= w; ++j) {
      for (int i = 0; i < f && c.ox + i <= w; ++i) {
        const double s = fine_score(field, cells_per_angle[static_cast<std::size_t>(c.angle)],
                                    c.ox + i, c.oy + j);
        if (s > best.score) best = {s, c.angle, c.ox + i, c.oy + j};
      }
    }
  }
  const int k = best.angle - lattice.angle_steps;
  const double yaw = guess.yaw() + k * lattice.angle_step_rad;
  const bool on_edge = std::abs(best.ox) == w || std::abs(best.oy) == w ||
                       (lattice.angle_steps > 0 && std::abs(k) == lattice.angle_steps);
  return {lattice_pose(guess, yaw, best.ox, best.oy, res), best.score, on_edge};
}

// Refinement of the correlative search's best pose, score and covariance.
// `window`: the search window around `guess` that found it (the lattice of the covariance).
std::optional<ScanMatch> refine_found(const LikelihoodField& field, const ViewedPoints& all,
                                      const Pose2& guess, const SearchResult& found,
                                      const ScanMatcherConfig& window,
                                      const ScanMatcherConfig& config, double point_weight) {
  const Pose2& coarse_pose = found.pose;
  const double coarse_score = found.score;
  const std::vector<Vec2>& points_robot = all.points;
  // Refine on the inliers at the search's pose: points far from any map point (newly seen
  // walls) sit on the tails of the field and would pull the pose towards the map's edges.
  ViewedPoints inliers{{}, {}, all.apart};
  inliers.points.reserve(points_robot.size());
  const FastTransform at_coarse(coarse_pose);
  for (std::size_t i = 0; i < points_robot.size(); ++i) {
    const std::uint8_t compatible = all.compatible(i, coarse_pose.yaw());
    if (field.interpolate(at_coarse(points_robot[i]), compatible) < kInlierLikelihood) continue;
    inliers.points.push_back(points_robot[i]);
    if (!all.normals.empty()) inliers.normals.push_back(all.normals[i]);
  }
  if (inliers.points.size() < config.min_points) return std::nullopt;
  Refinement r = refine(field, inliers, coarse_pose, config.max_iterations);
  // The refinement must stay in the basin the search found: about one lattice cell.
  const double moved = (r.pose.translation() - coarse_pose.translation()).norm();
  if (moved > 2.0 * config.resolution_m ||
      std::abs(wrap_angle(r.pose.yaw() - coarse_pose.yaw())) > deg_to_rad(2.0)) {
    r = evaluate(field, inliers, coarse_pose, nullptr);
  }
  const double n = static_cast<double>(points_robot.size());
  double score = 0.0;
  const FastTransform at_match(r.pose);
  for (std::size_t i = 0; i < points_robot.size(); ++i) {
    score += field.interpolate(at_match(points_robot[i]), all.compatible(i, r.pose.yaw()));
  }
  score /= n;
  if (score < config.min_score) return std::nullopt;
  ScanMatch match;
  const double information = information_per_cost(r, inliers.points.size(), point_weight);
  match.hessian_cov = hessian_covariance(r, information);
  std::optional<Cov3> lattice;
  if (config.cover_with_lattice) {
    lattice = lattice_covariance_of(field, all, guess, window, information);
    match.lattice_cov = *lattice;
  }
  match.pose = {r.pose, match_covariance(match.hessian_cov, lattice, config)};
  match.score = score;
  match.correlative_score = coarse_score;
  match.iterations = r.iterations;
  return match;
}

// The window of +- window_sigmas standard deviations of the prior, within the configured one.
ScanMatcherConfig narrowed(const ScanMatcherConfig& config, const Cov3& prior) {
  const Eigen::Matrix2d xy = prior.topLeftCorner<2, 2>();
  const double half_trace = 0.5 * (xy(0, 0) + xy(1, 1));
  const double det = xy(0, 0) * xy(1, 1) - xy(0, 1) * xy(1, 0);
  const double largest = half_trace + std::sqrt(std::max(0.0, half_trace * half_trace - det));
  ScanMatcherConfig narrow = config;
  narrow.search_linear_m = std::clamp(config.window_sigmas * std::sqrt(std::max(0.0, largest)),
                                      config.min_search_linear_m, config.search_linear_m);
  narrow.search_angular_rad =
      std::clamp(config.window_sigmas * std::sqrt(std::max(0.0, prior(2, 2))),
                 config.min_search_angular_rad, config.search_angular_rad);
  return narrow;
}

}  // namespace

std::pair<Pose2, double> correlative_search(const LikelihoodField& field,
                                            const std::vector<Vec2>& points_robot,
                                            const Pose2& guess, const ScanMatcherConfig& config) {
  const SearchResult r = search(field, viewed(points_robot, config), guess, config);
  return {r.pose, r.score};
}

std::optional<ScanMatch> match_scan(const LikelihoodField& field,
                                    const std::vector<Vec2>& points_robot, const Pose2& guess,
                                    const ScanMatcherConfig& config, const Cov3* prior_cov) {
  if (points_robot.size() < config.min_points) return std::nullopt;
  // Normals from the whole scan (neighbours in scan order), then strided with their points.
  const ViewedPoints all = viewed(points_robot, config);
  const ViewedPoints search_points = strided(all, config.max_search_points);
  const ViewedPoints refine_points = strided(all, config.max_refine_points);
  const double weight =
      static_cast<double>(points_robot.size()) / static_cast<double>(refine_points.points.size());
  if (prior_cov != nullptr && config.window_sigmas > 0.0 && prior_cov->allFinite()) {
    // Widen the window twofold until the best pose lies inside it (or it is the full one).
    ScanMatcherConfig window = narrowed(config, *prior_cov);
    while (window.search_linear_m < config.search_linear_m ||
           window.search_angular_rad < config.search_angular_rad) {
      const SearchResult found = search(field, search_points, guess, window);
      if (!found.on_edge) {
        std::optional<ScanMatch> m =
            refine_found(field, refine_points, guess, found, window, config, weight);
        if (m) return m;
        break;  // rejected inside a narrow window: try the full one
      }
      window.search_linear_m = std::min(2.0 * window.search_linear_m, config.search_linear_m);
      window.search_angular_rad =
          std::min(2.0 * window.search_angular_rad, config.search_angular_rad);
    }
  }
  return refine_found(field, refine_points, guess, search(field, search_points, guess, config),
                      config, config, weight);
}

ScanMatcher::ScanMatcher(const ScanMatcherConfig& config) : config_(config) { config_.validate(); }

std::optional<ScanMatch> ScanMatcher::match(const std::vector<Vec2>& points_robot,
                                            const Pose2& guess, const Cov3* prior_cov) const {
  if (!field_) return std::nullopt;
  return match_scan(*field_, points_robot, guess, config_, prior_cov);
}

bool ScanMatcher::wants_keyframe(const Pose2& pose) const {
  if (keyframes_.empty()) return true;
  const Pose2& last = keyframes_.back().pose;
  return (pose.translation() - last.translation()).norm() >= config_.keyframe_distance_m ||
         std::abs(wrap_angle(pose.yaw() - last.yaw())) >= config_.keyframe_angle_rad;
}

void ScanMatcher::insert(const std::vector<Vec2>& points_robot, const Pose2& pose) {
  Keyframe k{.pose = pose};
  k.points_world.reserve(points_robot.size());
  const FastTransform T(pose);
  const bool with_normals = normal_sectors_apart(config_) < kNormalSectors / 2;
  for (const Vec2& p : points_robot) k.points_world.push_back(T(p));
  if (with_normals) {
    // Each point's surface normal in the world frame (unknown: matches every sector).
    for (const double normal : surface_normals(points_robot)) {
      k.normal_bits.push_back(std::isnan(normal) ? LikelihoodField::kAllNormalSectors
                                                 : normal_sector_bit(pose.yaw() + normal));
    }
  }
  keyframes_.push_back(std::move(k));
  while (keyframes_.size() > config_.window_keyframes) keyframes_.pop_front();
  field_.emplace(map_points(), config_.resolution_m, config_.likelihood_sigma_m,
                 field_margin_m(config_),
                 config_.coarse_factor,
                 with_normals ? map_normal_bits() : std::vector<std::uint8_t>{});
}

double field_margin_m(const ScanMatcherConfig& config) {
  return config.search_linear_m + 3.0 * config.likelihood_sigma_m +
         (config.coarse_factor + 2) * config.resolution_m;
}

void ScanMatcher::clear() {
  keyframes_.clear();
  field_.reset();
}

const Pose2& ScanMatcher::last_keyframe_pose() const {
  if (keyframes_.empty()) throw std::logic_error("ScanMatcher: the map is empty");
  return keyframes_.back().pose;
}

std::vector<std::uint8_t> ScanMatcher::map_normal_bits() const {
  std::vector<std::uint8_t> bits;
  for (auto it = keyframes_.rbegin(); it != keyframes_.rend(); ++it) {
    bits.insert(bits.end(), it->normal_bits.begin(), it->normal_bits.end());
  }
  return bits;
}

std::vector<Vec2> ScanMatcher::map_points() const {
  std::vector<Vec2> points;
  // Newest first, so that the one-point-per-cell thinning keeps the freshest points.
  for (auto it = keyframes_.rbegin(); it != keyframes_.rend(); ++it) {
    points.insert(points.end(), it->points_world.begin(), it->points_world.end());
  }
  return points;
}

}  // namespace rfidslam::tracking
