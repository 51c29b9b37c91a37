// Fingerprints from UHF inquiries and their combination over short distances (Vorst & Zell
// 2010, Sect. IV-A, Eq. 2-3).
#include "rfidslam/fingerprints/fingerprint.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

namespace rfidslam::fingerprints {
namespace {

// Inquiries this far outside the odometry stream are clamped to its ends; further is an error.
constexpr double kClampTolerance_s = 1.0;

/// Appends a pose to the odometry track, accumulating |translation| and |rotation|.
void append_sample(std::vector<OdometrySample>& track, double t_s, const Pose2& pose) {
  OdometrySample s{.t_s = t_s, .pose = pose};
  if (!track.empty()) {
    const OdometrySample& last = track.back();
    s.travel_m = last.travel_m + (pose.translation() - last.pose.translation()).norm();
    s.rotation_rad = last.rotation_rad + std::abs(wrap_angle(pose.yaw() - last.pose.yaw()));
  }
  track.push_back(s);
}

std::vector<OdometrySample> track_from_stream(const std::vector<StampedPose>& odometry) {
  std::vector<OdometrySample> track;
  track.reserve(odometry.size());
  for (const StampedPose& p : odometry) append_sample(track, p.t_s, p.pose);
  return track;
}

/// Differential-drive dead reckoning from cumulative wheel ticks (midpoint heading).
std::vector<OdometrySample> track_from_ticks(const Run& run) {
  const RobotDescription& robot = run.info.robot_description;
  if (!(robot.ticks_per_metre > 0.0) || !(robot.track_width_m > 0.0)) {
    throw std::invalid_argument(
        "fingerprints: run has wheel ticks but no ticks_per_metre / track_width_m");
  }
  auto side_m = [&](const WheelTicks& w, Wheel front, Wheel rear) {
    const auto f = w.ticks[static_cast<std::size_t>(front)];
    const auto r = w.ticks[static_cast<std::size_t>(rear)];
    return 0.5 * static_cast<double>(f + r) / robot.ticks_per_metre;
  };
  std::vector<OdometrySample> track;
  Pose2 pose;
  for (std::size_t k = 0; k < run.wheel_ticks.size(); ++k) {
    const WheelTicks& w = run.wheel_ticks[k];
    if (k > 0) {
      const WheelTicks& prev = run.wheel_ticks[k - 1];
      const double dl = side_m(w, Wheel::kFrontLeft, Wheel::kRearLeft) -
                        side_m(prev, Wheel::kFrontLeft, Wheel::kRearLeft);
      const double dr = side_m(w, Wheel::kFrontRight, Wheel::kRearRight) -
                        side_m(prev, Wheel::kFrontRight, Wheel::kRearRight);
      const double d = 0.5 * (dl + dr);
      const double dyaw = (dr - dl) / robot.track_width_m;
      const double mid = pose.yaw() + 0.5 * dyaw;
      pose = Pose2(pose.x() + d * std::cos(mid), pose.y() + d * std::sin(mid), pose.yaw() + dyaw);
    }
    append_sample(track, w.t_s, pose);
  }
  return track;
}

/// The first sample at or after t_s: a short walk forward from `from` when t_s is not before
/// it (inquiries in time order: O(1) each, session 8), else a binary search.
std::vector<OdometrySample>::const_iterator first_at_or_after(
    const std::vector<OdometrySample>& track, double t_s,
    std::vector<OdometrySample>::const_iterator from) {
  const auto before = [](const OdometrySample& s, double t) { return s.t_s < t; };
  if (from != track.begin() && !before(*(from - 1), t_s)) {
    return std::lower_bound(track.begin(), from, t_s, before);
  }
  for (int step = 0; step < 16; ++step, ++from) {
    if (from == track.end() || !before(*from, t_s)) return from;
  }
  return std::lower_bound(from, track.end(), t_s, before);
}

/// Linear interpolation of the track at t (yaw along the shorter arc); `hint` is the previous
/// inquiry's position in the track, updated.
OdometrySample interpolate(const std::vector<OdometrySample>& track, double t_s,
                           std::size_t inquiry,
                           std::vector<OdometrySample>::const_iterator& hint) {
  if (t_s < track.front().t_s - kClampTolerance_s || t_s > track.back().t_s + kClampTolerance_s) {
    throw std::invalid_argument("fingerprints: UHF inquiry " + std::to_string(inquiry) +
                                " at t=" + std::to_string(t_s) +
                                " s lies outside the odometry (" +
                                std::to_string(track.front().t_s) + " to " +
                                std::to_string(track.back().t_s) + " s)");
  }
  const auto it = first_at_or_after(track, t_s, hint);
  hint = it;
  OdometrySample out;
  if (it == track.begin()) {
    out = track.front();
  } else if (it == track.end()) {
    out = track.back();
  } else {
    const OdometrySample& a = *(it - 1);
    const OdometrySample& b = *it;
    const double span = b.t_s - a.t_s;
    const double u = span > 0.0 ? (t_s - a.t_s) / span : 1.0;
    const Vec2 p = (1.0 - u) * a.pose.translation() + u * b.pose.translation();
    const double yaw = a.pose.yaw() + u * wrap_angle(b.pose.yaw() - a.pose.yaw());
    out.pose = Pose2(p, yaw);
    out.travel_m = a.travel_m + u * (b.travel_m - a.travel_m);
    out.rotation_rad = a.rotation_rad + u * (b.rotation_rad - a.rotation_rad);
  }
  out.t_s = t_s;
  return out;
}

/// Sorts entries by tag and adds the weights of equal tags, in place (no second allocation:
/// this runs once per fingerprint and antenna, twice per inquiry at scale).
void merge_entries(SparseCounts& entries) {
  std::sort(entries.begin(), entries.end(),
            [](const TagWeight& a, const TagWeight& b) { return a.tag < b.tag; });
  std::size_t out = 0;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    if (out > 0 && entries[out - 1].tag == entries[k].tag) {
      entries[out - 1].weight += entries[k].weight;
    } else {
      entries[out++] = entries[k];
    }
  }
  entries.resize(out);
}

std::string antenna_error(std::size_t inquiry, double t_s, std::uint32_t antenna,
                          std::size_t antennas) {
  return "fingerprints: UHF inquiry " + std::to_string(inquiry) + " at t=" +
         std::to_string(t_s) + " s: antenna " + std::to_string(antenna) +
         " is unknown: the robot has " + std::to_string(antennas) + " UHF antenna(s), 0.." +
         std::to_string(antennas - 1);
}

}  // namespace

std::vector<OdometrySample> odometry_at_inquiries(const Run& run) {
  std::vector<OdometrySample> track;
  if (!run.odometry.empty()) {
    track = track_from_stream(run.odometry);
  } else if (!run.wheel_ticks.empty()) {
    track = track_from_ticks(run);
  } else {
    throw std::invalid_argument("fingerprints: run has neither an odometry stream nor wheel ticks");
  }
  std::vector<OdometrySample> out;
  out.reserve(run.uhf_inquiries.size());
  auto hint = track.cbegin();
  for (std::size_t k = 0; k < run.uhf_inquiries.size(); ++k) {
    out.push_back(interpolate(track, run.uhf_inquiries[k].t_s, k, hint));
  }
  return out;
}

std::size_t antenna_count(const Run& run) {
  if (run.uhf_inquiries.empty()) {
    throw std::invalid_argument("fingerprints: run has no UHF inquiries");
  }
  const std::size_t described = run.info.robot_description.T_robot_uhf_antennas.size();
  if (described > 0) return described;
  std::uint32_t largest = 0;
  for (const UhfInquiry& q : run.uhf_inquiries) {
    for (const UhfAntennaReads& a : q.antennas) largest = std::max(largest, a.antenna);
  }
  return std::size_t{largest} + 1;
}

namespace {

/// make_fingerprints' argument checks; the antennas serially, so the error names the first
/// bad inquiry.
void check_inquiries(const Run& run, std::size_t antennas,
                     const std::vector<OdometrySample>& odometry) {
  if (antennas == 0) throw std::invalid_argument("fingerprints: antenna count must be > 0");
  if (odometry.size() != run.uhf_inquiries.size()) {
    throw std::invalid_argument("fingerprints: one odometry sample per inquiry required");
  }
  for (std::size_t k = 0; k < run.uhf_inquiries.size(); ++k) {
    const UhfInquiry& q = run.uhf_inquiries[k];
    for (const UhfAntennaReads& reads : q.antennas) {
      if (reads.antenna >= antennas) {
        throw std::invalid_argument(antenna_error(k, q.t_s, reads.antenna, antennas));
      }
    }
  }
}

/// Raw fingerprint F_k of inquiry k into `out` (its vectors cleared and refilled, so a reused
/// buffer keeps its capacity; a fresh one gets exact sizes, no growth slack).
void raw_fingerprint(const Run& run, std::size_t k, std::size_t antennas,
                     const OdometrySample& odometry, Fingerprint& out) {
  const UhfInquiry& q = run.uhf_inquiries[k];
  out.inquiry = k;
  out.odometry = odometry;
  out.antennas.resize(antennas);
  for (SparseCounts& a : out.antennas) a.clear();
  for (const UhfAntennaReads& reads : q.antennas) {
    out.antennas[reads.antenna].reserve(out.antennas[reads.antenna].size() + reads.tags.size());
  }
  for (const UhfAntennaReads& reads : q.antennas) {
    for (const UhfTagCount& c : reads.tags) {
      if (c.count > 0) out.antennas[reads.antenna].push_back({c.tag, double(c.count)});
    }
  }
  for (SparseCounts& a : out.antennas) merge_entries(a);
}

}  // namespace

bool has_no_entry(const Fingerprint& f) {
  return std::all_of(f.antennas.begin(), f.antennas.end(),
                     [](const SparseCounts& a) { return a.empty(); });
}

std::vector<Fingerprint> make_fingerprints(const Run& run, std::size_t antennas,
                                           const std::vector<OdometrySample>& odometry) {
  check_inquiries(run, antennas, odometry);
  std::vector<Fingerprint> out(run.uhf_inquiries.size());
  tbb::parallel_for(std::size_t{0}, out.size(), [&](std::size_t k) {
    raw_fingerprint(run, k, antennas, odometry[k], out[k]);
  });
  return out;
}

double combination_weight(const OdometrySample& t, const OdometrySample& j,
                          const FingerprintConfig& config) {
  const double dd = t.travel_m - j.travel_m;
  const double dr = t.rotation_rad - j.rotation_rad;
  if (dd > config.combine_distance_m || dr > config.combine_rotation_rad) return 0.0;  // Eq. (2)
  const double d = dd * dd / (config.combine_distance_m * config.combine_distance_m) +
                   dr * dr / (config.combine_rotation_rad * config.combine_rotation_rad);  // (3)
  return std::exp(-0.5 * d);
}

Fingerprint combine_one(const std::vector<Fingerprint>& raw, std::size_t t,
                        const FingerprintConfig& config) {
  const Fingerprint& ft = raw.at(t);
  std::vector<SparseCounts> sums(ft.antennas.size());
  // d and r only grow along the run, so the first j that fails Eq. (2) ends the window.
  std::size_t first = t + 1;
  while (first > 0 && combination_weight(ft.odometry, raw[first - 1].odometry, config) != 0.0) {
    --first;
  }
  // Each raw vector is sorted by tag: a k-way merge of the window's vectors (newest first on
  // equal tags, the order the sums were always meant to have) into a per-thread buffer, then
  // copied at its final size. Session 5: was concatenate + sort + merge (the sort was 3/4 of
  // the step at scale); at 10^6 inquiries growing the sums in place had fragmented the heap.
  thread_local SparseCounts scratch;
  thread_local std::vector<double> weight;
  thread_local std::vector<const TagWeight*> head;
  thread_local std::vector<const TagWeight*> end;
  const std::size_t window = t + 1 - first;
  weight.resize(window);
  head.resize(window);
  end.resize(window);
  for (std::size_t n = 0; n < window; ++n) {  // n = 0 is t, the newest
    weight[n] = combination_weight(ft.odometry, raw[t - n].odometry, config);
  }
  for (std::size_t a = 0; a < sums.size(); ++a) {
    scratch.clear();
    for (std::size_t n = 0; n < window; ++n) {
      const SparseCounts& v = raw[t - n].antennas[a];
      head[n] = v.data();
      end[n] = v.data() + v.size();
    }
    for (;;) {
      bool any = false;
      TagId next;
      for (std::size_t n = 0; n < window; ++n) {
        if (head[n] != end[n] && (!any || head[n]->tag < next)) {
          next = head[n]->tag;
          any = true;
        }
      }
      if (!any) break;
      double sum = 0.0;  // 0 + x is x: the first term enters exactly
      for (std::size_t n = 0; n < window; ++n) {
        if (head[n] == end[n] || head[n]->tag != next) continue;
        sum += weight[n] * head[n]->weight;
        ++head[n];
      }
      scratch.push_back({next, sum});
    }
    sums[a].assign(scratch.begin(), scratch.end());
  }
  return Fingerprint{.inquiry = ft.inquiry, .odometry = ft.odometry, .antennas = std::move(sums)};
}

std::vector<Fingerprint> combine_fingerprints(const std::vector<Fingerprint>& raw,
                                              const FingerprintConfig& config) {
  std::vector<Fingerprint> out(raw.size());  // each G_t depends only on raw: any order
  tbb::parallel_for(std::size_t{0}, raw.size(),
                    [&](std::size_t t) { out[t] = combine_one(raw, t, config); });
  return out;
}

CombinedRun combine_run(const Run& run, std::size_t antennas,
                        const std::vector<OdometrySample>& odometry,
                        const FingerprintConfig& config) {
  check_inquiries(run, antennas, odometry);
  CombinedRun out;
  out.combined.resize(run.uhf_inquiries.size());
  std::atomic<std::size_t> empty{0};
  tbb::enumerable_thread_specific<std::vector<Fingerprint>> buffers;
  constexpr std::size_t kBlock = 4096;  // inquiries per task; the window adds ~5 to each
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.combined.size(), kBlock),
                    [&](const tbb::blocked_range<std::size_t>& r) {
    // d and r only grow along the run, so no later inquiry's window (Eq. 2) reaches further
    // back than the block's first one: the raw fingerprints from there on suffice, and
    // combine_one, walking back from t, stops at the same j as on the whole run's.
    std::size_t first = r.begin();
    while (first > 0 &&
           combination_weight(odometry[r.begin()], odometry[first - 1], config) != 0.0) {
      --first;
    }
    std::vector<Fingerprint>& raw = buffers.local();
    if (raw.size() < r.end() - first) raw.resize(r.end() - first);
    std::size_t none = 0;
    for (std::size_t k = first; k < r.end(); ++k) {
      raw_fingerprint(run, k, antennas, odometry[k], raw[k - first]);
      if (k >= r.begin()) none += has_no_entry(raw[k - first]);
    }
    for (std::size_t t = r.begin(); t < r.end(); ++t) {
      out.combined[t] = combine_one(raw, t - first, config);
    }
    empty += none;
  });
  out.empty_inquiries = empty;
  return out;
}

std::size_t distinct_tags(const Fingerprint& f) {
  std::vector<TagId> ids;
  for (const SparseCounts& a : f.antennas) {
    for (const TagWeight& e : a) ids.push_back(e.tag);
  }
  std::sort(ids.begin(), ids.end());
  return static_cast<std::size_t>(std::unique(ids.begin(), ids.end()) - ids.begin());
}

}  // namespace rfidslam::fingerprints
