// Utility of a frontier cell f (Kleiner Eq. 7-8, interpreted; DESIGN step 9):
//   U(f) = k(f) - gamma * sum_{l_i in V_o, |l_i - f| < eps} w(|l_i - f|, age(l_i)),
//   w(d, a) = (1 - d / eps) * exp(-max(a, 0) / tau),
// k(f) = 1 when an F_o cell (a frontier of another robot) lies within k_radius of f, else 0.
// V_o: the locations of V_r visited or planned by other robots (own ones are already in the
// robot's map). Planned locations (time stamp in the future) weigh fully. docs/exploration.md.
// Variants for the utility sweep (kleiner-fig3c-utility, docs/exploration.md): the fall-off
// radius r_v <= eps in place of eps in the sum and in w, and one UtilityVariant (each measured
// worse somewhere and off by default) in place of the plain sum. Beyond the paper: with coarse
// maps on the tags, U(f) also loses explored_penalty where others reported the coarse cells
// around f explored (RobotMemory::explored_around).
#pragma once

#include <string_view>

#include "rfidslam/core/types.hpp"
#include "rfidslam/explore/tag_memory.hpp"
#include "rfidslam/mapping/occupancy_grid.hpp"

namespace rfidslam::explore {

/// The form of the visit penalty P (the sum over others' visits above). kDefault is the plain
/// sum; the others were tried against the heavy tail of rfid runs, each measured and rejected.
enum class UtilityVariant {
  kDefault,
  /// Saturating: gamma * (1 - exp(-P)) instead of gamma * P, which bounds the detour others'
  /// visits can cause to gamma / beta (session 4).
  kSaturate,
  /// When k(f) = 1 (another robot reported a frontier cell near f still open after its visits
  /// there), only planned (future) visits count: the past ones did not explore f (session 5).
  kOpenIgnoresPast,
  /// Only others' visits at places this robot has not mapped itself count (the map cell at the
  /// visit is unknown to it): where it has been or seen, another robot's visit tells it nothing
  /// about what lies beyond its frontier (session 6).
  kUnseenOnly,
  /// Only others' visits from which f is in sight count: the straight line from the visit to f
  /// crosses no cell that this robot's map shows occupied (session 6).
  kLineOfSight,
  /// A place counts once however many other robots visited it: per memory bucket only the
  /// heaviest (newest) of the other robots' entries is summed (session 7).
  kCountPlaceOnce,
  /// Others' visits at places this robot has been itself (its own V_r bucket) do not count:
  /// from there it saw what they saw (session 7).
  kSkipOwnPlaces,
};
std::string_view to_string(UtilityVariant variant);
/// Parses "default", "saturate", "open_ignores_past", "unseen_only", "line_of_sight",
/// "count_place_once", "skip_own_places"; throws ConfigError otherwise.
UtilityVariant parse_utility_variant(std::string_view name);

struct UtilityConfig {
  double gamma = 1.0;      ///< weight of visited locations against k(f) (sweep: docs) [-]
  double tau_s = 600.0;    ///< age at which a visit weighs 1/e [s]
  double k_radius_m = 0.75;  ///< an F_o cell this close makes k(f) = 1 [m]
  double visit_radius_m = 0.0;  ///< r_v: visits this close count, w falls to 0 there; 0 = eps [m]
  UtilityVariant variant = UtilityVariant::kDefault;
  /// Subtracted from U(f) when the coarse cells of f and of its 4-neighbours (one step of the
  /// robot's map grid, or 0.2 m without a map) were read as explored on tags [-]
  double explored_penalty = 1.0;
  void validate() const;   ///< throws ConfigError naming the bad fields
};

/// w(d, a) above; 0 for d >= eps.
double visited_weight(double distance_m, double age_s, double epsilon_m, double tau_s);

/// The two terms of U(f): U = k - penalty.
struct UtilityTerms {
  double k = 0.0;        ///< k(f): 1 when a frontier cell of others lies within k_radius
  double penalty = 0.0;  ///< gamma times the (saturated) sum over others' visits, plus
                         ///< explored_penalty where others reported the area explored
  double value() const { return k - penalty; }
};

/// U(f) at time t_s from the robot's memory (its V_r and F_o); `own_map` (the robot's map) is
/// needed by kUnseenOnly and kLineOfSight and ignored otherwise (nullptr: every visit counts).
UtilityTerms frontier_utility_terms(const Vec2& f, double t_s, const RobotMemory& memory,
                                    const UtilityConfig& config,
                                    const mapping::OccupancyGrid* own_map = nullptr);
/// frontier_utility_terms(...).value().
double frontier_utility(const Vec2& f, double t_s, const RobotMemory& memory,
                        const UtilityConfig& config,
                        const mapping::OccupancyGrid* own_map = nullptr);

}  // namespace rfidslam::explore
