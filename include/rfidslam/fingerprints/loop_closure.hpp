// Loop-closure candidates and their screening (Vorst & Zell 2010, Sect. IV-C.1-3): pairs far
// apart in travelled distance that the k-NN classifier calls LC+ with p >= theta_p, thinned to
// the best candidate within theta_w along the path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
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
/// per i the index's index_candidates_per_query best partners (TagIndex::query), with i and j
/// multiples of index_stride.
std::vector<std::pair<std::size_t, std::size_t>> candidate_pairs(
    const std::vector<Fingerprint>& combined, const FingerprintConfig& config);

/// Index of the first fingerprint that is less than min_loop_travel_m before fingerprint i
/// (so j < loop_horizon(...) are the partners the travel rule allows).
std::size_t loop_horizon(const std::vector<Fingerprint>& combined, std::size_t i,
                         double min_loop_travel_m);

/// What a TagIndex query returns: how many partners, from how many postings, how spread out.
struct IndexQuery {
  std::size_t count = 4;           ///< partners returned
  std::size_t max_posting = 1024;  ///< per (tag, antenna): only the latest postings below the horizon
  double visit_window_m = 2.0;     ///< partners lie at least this far apart in travel [m]
  double min_score = 0.0;          ///< partners need s_ij >= this (a cheap gate before k-NN)
};

/// Inverted index (tag id, antenna) -> fingerprints that saw the tag on that antenna, with the
/// entry's weight divided by the antenna vector's norm; so one pass over a query's postings
/// gives every indexed fingerprint's score s_ij = sum_a cos(f_{i,a}, f_{j,a}), the sum of the
/// classifier's per-antenna cosine features (Eq. 4-5). Fingerprints are added in order.
/// Storage (session 5): one slot per tag id for all antennas, posting lists per (slot,
/// antenna), and postings name the added fingerprints by their order of addition (dense, so
/// a query's score array has one float per added fingerprint, not per fingerprint of the run).
class TagIndex {
 public:
  /// min_weight: entries with weight / norm below it are neither posted nor read by a query
  /// (they add at most min_weight x the partner's weight to a cosine; 0: every entry).
  explicit TagIndex(double min_weight = 0.0);
  /// Adds fingerprint `index` (must exceed every index added before).
  void add(std::size_t index, const Fingerprint& f);
  /// Adds combined[k] for every k of `which` (increasing, above every index added before):
  /// the same index as add() one by one, built one antenna per task.
  void add_all(const std::vector<Fingerprint>& combined, const std::vector<std::size_t>& which);
  /// Where a query's entry (antenna, tag) found its posting list and that list's horizon.
  struct Cursor {
    std::uint64_t tag = 0;
    std::uint32_t antenna = 0;
    std::uint32_t slot = 0;  ///< the list, or kNoList
    std::uint32_t end = 0;   ///< first posting at or above the query's horizon
  };
  /// Reusable buffers of a query (one per thread).
  struct Scratch {
    std::vector<float> score;            ///< s_ij per added fingerprint (0 when untouched)
    std::vector<std::uint32_t> touched;  ///< added fingerprints with a posting read (a prefix)
    /// The previous query's cursors in entry order (session 9): successive fingerprints share
    /// most tags and their horizons hardly move (at 10^4 the reused ones did not move at all), so a query starts each shared
    /// list's horizon search where the previous query's ended, without the slot lookup.
    std::vector<Cursor> previous;
    std::vector<Cursor> current;
    std::vector<float> weight;  ///< the current query's weight / norm per cursor
    std::uint64_t version = 0;  ///< of the index the cursors belong to (0: none)
  };
  /// Up to q.count fingerprints j below `horizon`, greedily by descending s_ij (ties: the
  /// smaller j), skipping any j less than q.visit_window_m of travel from one already taken
  /// (one partner per earlier visit of the place), and none with s_ij < q.min_score. Per (tag, antenna) only the latest
  /// q.max_posting postings below the horizon are read, so an index holding later fingerprints
  /// too gives the same answer (candidate_pairs builds it once and queries in parallel).
  /// Result sorted by j.
  std::vector<std::size_t> query(const Fingerprint& f, std::size_t horizon, const IndexQuery& q,
                                 Scratch& scratch) const;
  /// The same with the index's own scratch (one query at a time).
  std::vector<std::size_t> query(const Fingerprint& f, std::size_t horizon, const IndexQuery& q);
  std::size_t postings() const;
  /// Fingerprints added.
  std::size_t size() const { return fingerprint_.size(); }

 private:
  struct Posting {
    std::uint32_t added = 0;  ///< order of addition of the fingerprint
    float weight = 0.0f;      ///< entry weight / norm of the antenna vector
  };
  using List = std::vector<Posting>;
  /// Tag id -> list, open addressing with linear probing at load <= 1/2 (session 10: a
  /// std::unordered_map's bucket and node were two cold loads per list new to a query).
  class SlotMap {
   public:
    /// The list of `tag`, or kNoList.
    std::uint32_t find(std::uint64_t tag) const;
    /// The list of `tag`, inserting `list` (< kNoList) if it has none; true if inserted.
    std::pair<std::uint32_t, bool> try_emplace(std::uint64_t tag, std::uint32_t list);

   private:
    struct Entry {
      std::uint64_t tag = 0;
      std::uint32_t list = kNoList;  ///< kNoList: empty
    };
    void grow();
    std::vector<Entry> entries_;
    std::size_t size_ = 0;
  };
  /// The posting lists of one antenna (session 8: one slot map per antenna, so that the
  /// antennas are built in parallel).
  struct AntennaLists {
    SlotMap slot;  ///< tag id -> list
    std::vector<List> lists;
    std::size_t postings = 0;
  };
  /// Appends fingerprint `added`'s postings of one antenna vector.
  void post(AntennaLists& to, std::uint32_t added, const SparseCounts& v) const;
  /// Records fingerprint `index` as the next added one; returns its order of addition.
  std::uint32_t append(std::size_t index, const Fingerprint& f);

  /// Cursor::slot of an entry whose tag has no list on that antenna.
  static constexpr std::uint32_t kNoList = 0xffffffffu;
  /// The slot of (tag, antenna)'s list, or kNoList.
  std::uint32_t slot_of(std::uint64_t tag, std::size_t antenna) const;

  double min_weight_ = 0.0;
  /// Unique over all indices, renewed whenever postings are added (a scratch's cursors expire).
  std::uint64_t version_ = 0;
  std::vector<AntennaLists> antennas_;
  std::vector<std::uint32_t> fingerprint_;  ///< per added: its index
  std::vector<double> travel_;              ///< per added: travel_m
  Scratch scratch_;
};

/// The query settings of a config (index_candidates_per_query, index_max_posting,
/// index_visit_window_m, index_min_score).
IndexQuery index_query(const FingerprintConfig& config);

/// True if fingerprint i is indexed and queried under config (exhaustive: every one).
bool is_indexed(std::size_t i, const FingerprintConfig& config);

/// True if fingerprint j is added to the index: indexed and a multiple of
/// index_coarse_stride (coarse-to-fine: queries read 1/stride of the postings and
/// refine_partners searches each coarse partner's neighbours).
bool is_posted(std::size_t j, const FingerprintConfig& config);

/// s_ij = sum_a cos(f_ia, f_ja), the index's score (double; the index sums floats).
double summed_cosine(const Fingerprint& a, const Fingerprint& b);

/// Coarse-to-fine: each coarse partner c (a posted fingerprint) is replaced by the indexed j
/// within index_coarse_stride - 1 of c (and below `horizon`) with the highest summed_cosine
/// with fingerprint i (ties: the smaller j); duplicates merged; sorted. Identity at stride 1.
std::vector<std::size_t> refine_partners(const std::vector<Fingerprint>& combined, std::size_t i,
                                         std::vector<std::size_t> coarse, std::size_t horizon,
                                         const FingerprintConfig& config);

/// The partners j of query i under config.search (online use): all j below the horizon, or
/// the index's top candidates, refined (the index must hold the posted fingerprints of 0..i-1; none
/// when i is not indexed).
std::vector<std::size_t> candidate_partners(const std::vector<Fingerprint>& combined,
                                            std::size_t i, TagIndex& index,
                                            const FingerprintConfig& config);

/// Classifies pairs; keeps those with p >= posterior_threshold and p >= 1/2 (LC+ wins ties).
std::vector<LoopCandidate> classify_pairs(
    const std::vector<Fingerprint>& combined,
    const std::vector<std::pair<std::size_t, std::size_t>>& pairs, const LoopModel& model,
    const FingerprintConfig& config);

/// Sequence support (beyond the paper; config.support_min > 0): a revisit is seen along a
/// stretch, so a true closure (i, j) has neighbouring candidates (i', j') with
/// support_min_offset_m <= |d_i' - d_i| <= support_max_offset_m whose odometric displacement
/// from i to i' matches the one from j to j' (each in its own frame) within support_tolerance_m.
/// Returns the candidates with at least support_min such neighbours, in their order.
std::vector<LoopCandidate> supported_candidates(const std::vector<LoopCandidate>& candidates,
                                                const std::vector<Fingerprint>& combined,
                                                const FingerprintConfig& config);

/// Screening: a candidate survives if it beats every other candidate whose outgoing node lies
/// within screening_window_m of its own along the path: higher posterior, then more tag ids in
/// the outgoing fingerprint (the paper's keys), then the higher summed_cosine of the pair (the
/// most similar partner among equally certain ones: the posterior saturates at 1 for a run of
/// neighbouring j), then the smaller (i, j). Result sorted by (i, j).
std::vector<LoopCandidate> screen_candidates(const std::vector<LoopCandidate>& candidates,
                                             const std::vector<Fingerprint>& combined,
                                             const FingerprintConfig& config);

}  // namespace rfidslam::fingerprints
