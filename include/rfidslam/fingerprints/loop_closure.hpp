// Loop-closure candidates and their screening (Vorst & Zell 2010, Sect. IV-C.1-3): pairs far
// apart in travelled distance that the k-NN classifier calls LC+ with p >= theta_p, thinned to
// the best candidate within theta_w along the path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "rfidslam/fingerprints/config.hpp"
#include "rfidslam/fingerprints/features.hpp"
#include "rfidslam/fingerprints/fingerprint.hpp"
#include "rfidslam/fingerprints/knn.hpp"

namespace rfidslam::fingerprints {

/// Candidate (i, j, p_ij): fingerprint i (the later, "outgoing" node) looks like j (earlier).
struct LoopCandidate {
  std::size_t i = 0;
  std::size_t j = 0;
  double posterior = 0.0;
  auto operator<=>(const LoopCandidate&) const = default;
};

/// The model the candidates are classified with.
struct LoopModel {
  const FeatureScaler& scaler;
  const KnnClassifier& classifier;
};

/// Pairs (i, j), j < i, to classify: all with d_i - d_j >= min_loop_travel_m (exhaustive), or
/// those sharing a tag id, the index_candidates_per_query with most shared ids per i.
std::vector<std::pair<std::size_t, std::size_t>> candidate_pairs(
    const std::vector<Fingerprint>& combined, const FingerprintConfig& config);

/// Index of the first fingerprint that is less than min_loop_travel_m before fingerprint i
/// (so j < loop_horizon(...) are the partners the travel rule allows).
std::size_t loop_horizon(const std::vector<Fingerprint>& combined, std::size_t i,
                         double min_loop_travel_m);

/// Inverted index tag id -> fingerprints that saw it (in insertion order), for sub-quadratic
/// candidate generation; fingerprints are added in order, each after it has been queried.
class TagIndex {
 public:
  /// Adds fingerprint `index` (must exceed every index added before) under its tag ids.
  void add(std::size_t index, const Fingerprint& f);
  /// Reusable buffers of a query (one per thread).
  struct Scratch {
    std::vector<std::uint32_t> shared;   ///< shared-tag count per fingerprint
    std::vector<std::uint32_t> touched;  ///< fingerprints with shared > 0
  };
  /// The up to `count` fingerprints below `horizon` sharing most tag ids with f; per tag only
  /// the latest `max_posting` postings below the horizon are read. Ties: the smaller index.
  /// Reads only postings below the horizon, so an index holding later fingerprints too gives
  /// the same answer (candidate_pairs builds it once and queries in parallel).
  std::vector<std::size_t> query(const Fingerprint& f, std::size_t horizon, std::size_t count,
                                 std::size_t max_posting, Scratch& scratch) const;
  /// The same with the index's own scratch (one query at a time).
  std::vector<std::size_t> query(const Fingerprint& f, std::size_t horizon, std::size_t count,
                                 std::size_t max_posting);
  std::size_t postings() const { return postings_; }
  std::size_t size() const { return next_; }

 private:
  std::unordered_map<TagId, std::vector<std::uint32_t>> lists_;
  std::size_t postings_ = 0;
  std::size_t next_ = 0;
  Scratch scratch_;
};

/// The partners j of query i under config.search (online use): all j below the horizon, or
/// the index's top candidates (the index must hold fingerprints 0..i-1).
std::vector<std::size_t> candidate_partners(const std::vector<Fingerprint>& combined,
                                            std::size_t i, TagIndex& index,
                                            const FingerprintConfig& config);

/// Classifies pairs; keeps those with p >= posterior_threshold and p >= 1/2 (LC+ wins ties).
std::vector<LoopCandidate> classify_pairs(
    const std::vector<Fingerprint>& combined,
    const std::vector<std::pair<std::size_t, std::size_t>>& pairs, const LoopModel& model,
    const FingerprintConfig& config);

/// Screening: a candidate survives if it beats every other candidate whose outgoing node lies
/// within screening_window_m of its own along the path: higher posterior, then more tag ids in
/// the outgoing fingerprint, then the smaller (i, j). Result sorted by (i, j).
std::vector<LoopCandidate> screen_candidates(const std::vector<LoopCandidate>& candidates,
                                             const std::vector<Fingerprint>& combined,
                                             const FingerprintConfig& config);

}  // namespace rfidslam::fingerprints
