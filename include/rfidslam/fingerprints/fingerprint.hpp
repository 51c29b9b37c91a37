// RFID fingerprints (Vorst & Zell 2010, Sect. IV-A): F_t = (f_t, x_t, d_t, r_t), per-antenna
// tag-count vectors with the odometric pose and the accumulated absolute translation and
// rotation; their combination over short distances, Eq. (2)-(3).
#pragma once

#include <cstddef>
#include <vector>

#include "rfidslam/core/ids.hpp"
#include "rfidslam/core/pose2.hpp"
#include "rfidslam/core/run_data.hpp"
#include "rfidslam/fingerprints/config.hpp"

namespace rfidslam::fingerprints {

/// One non-zero entry of a per-antenna detection vector.
struct TagWeight {
  TagId tag;
  double weight = 0.0;  ///< detection count, or combined frequency after Eq. (2)
};

/// A sparse detection vector f_{t,a}: sorted by tag id, unique tags, weights > 0.
using SparseCounts = std::vector<TagWeight>;

/// Odometric pose with the accumulated absolute translation and rotation since the start.
struct OdometrySample {
  double t_s = 0.0;
  Pose2 pose;            ///< x_t
  double travel_m = 0.0;   ///< d_t^Sigma
  double rotation_rad = 0.0;  ///< r_t^Sigma
};

/// A fingerprint F_t (or combined fingerprint G_t when `antennas` holds g_t).
struct Fingerprint {
  std::size_t inquiry = 0;             ///< index into Run::uhf_inquiries
  OdometrySample odometry;
  std::vector<SparseCounts> antennas;  ///< one vector per antenna, size A
};

/// Odometry at each UHF inquiry of the run: from the `odometry` stream if present, else
/// integrated from wheel ticks (differential drive: left = mean of the left wheels).
/// Throws std::invalid_argument when the run has neither, or an inquiry lies outside it.
std::vector<OdometrySample> odometry_at_inquiries(const Run& run);

/// Number of UHF antennas A: from the robot description, else 1 + the largest antenna index
/// seen. Throws std::invalid_argument if there are no inquiries.
std::size_t antenna_count(const Run& run);

/// Raw fingerprints F_t, one per inquiry. Counts of one tag reported twice by an antenna are
/// added. Throws std::invalid_argument naming the inquiry when an antenna index is >= A.
std::vector<Fingerprint> make_fingerprints(const Run& run, std::size_t antennas,
                                           const std::vector<OdometrySample>& odometry);

/// Weight w_j of Eq. (2)-(3) of fingerprint j for combined fingerprint t (j <= t).
double combination_weight(const OdometrySample& t, const OdometrySample& j,
                          const FingerprintConfig& config);

/// Combined fingerprints G_t = sum_j w_j f_j over the preceding fingerprints, Eq. (2).
std::vector<Fingerprint> combine_fingerprints(const std::vector<Fingerprint>& raw,
                                              const FingerprintConfig& config);

/// True when no antenna of f holds a tag (an inquiry that detected nothing).
bool has_no_entry(const Fingerprint& f);

/// Combined fingerprints of a run and how many of its inquiries detected no tag.
struct CombinedRun {
  std::vector<Fingerprint> combined;
  std::size_t empty_inquiries = 0;
};

/// combine_fingerprints(make_fingerprints(run, antennas, odometry), config) and the number of
/// raw fingerprints without any entry, bitwise the same, without holding the raw fingerprints
/// of the whole run: each block of inquiries forms those of its combination windows in a
/// buffer of its own (prepare_run, session 9: at 10^6 inquiries the raw fingerprints were a
/// gigabyte of fresh pages). Throws as make_fingerprints does.
CombinedRun combine_run(const Run& run, std::size_t antennas,
                        const std::vector<OdometrySample>& odometry,
                        const FingerprintConfig& config);

/// Combined fingerprint of raw[t] alone (for online use: needs only raw[0..t]).
Fingerprint combine_one(const std::vector<Fingerprint>& raw, std::size_t t,
                        const FingerprintConfig& config);

/// Number of distinct tag ids over all antennas of a fingerprint.
std::size_t distinct_tags(const Fingerprint& f);

}  // namespace rfidslam::fingerprints
