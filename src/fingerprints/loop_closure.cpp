// Loop-closure candidates, their classification and screening (Vorst & Zell 2010, IV-C).
#include "rfidslam/fingerprints/loop_closure.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "rfidslam/core/random.hpp"

namespace rfidslam::fingerprints {
namespace {

/// A candidate as screening compares it: the paper's two keys, then the pair's similarity.
struct Screened {
  LoopCandidate c;
  std::size_t tags = 0;   ///< distinct tag ids in the outgoing fingerprint i
  double cosine = 0.0;    ///< summed per-antenna cosine of the pair (i, j)
};

/// Screening order: true if a beats b (higher posterior, more tag ids at i, then - beyond the
/// paper - the higher summed cosine, then the smaller (i, j)).
bool beats(const Screened& a, const Screened& b) {
  if (a.c.posterior != b.c.posterior) return a.c.posterior > b.c.posterior;
  if (a.tags != b.tags) return a.tags > b.tags;
  if (a.cosine != b.cosine) return a.cosine > b.cosine;
  return std::pair(a.c.i, a.c.j) < std::pair(b.c.i, b.c.j);
}

}  // namespace

std::size_t loop_horizon(const std::vector<Fingerprint>& combined, std::size_t i,
                         double min_loop_travel_m) {
  const double limit = combined.at(i).odometry.travel_m - min_loop_travel_m;
  // travel_m never decreases along the run: the allowed partners are a prefix.
  const auto it = std::upper_bound(
      combined.begin(), combined.begin() + std::ptrdiff_t(i), limit,
      [](double d, const Fingerprint& f) { return d < f.odometry.travel_m; });
  return static_cast<std::size_t>(it - combined.begin());
}

namespace {

/// A fresh TagIndex version: unique over all indices of the process, never 0.
std::uint64_t next_version() {
  static std::atomic<std::uint64_t> last{0};
  return ++last;
}

}  // namespace

TagIndex::TagIndex(double min_weight) : min_weight_(min_weight), version_(next_version()) {
  if (!(min_weight >= 0.0)) throw std::invalid_argument("TagIndex: min_weight must be >= 0");
}

namespace {

/// std::lower_bound by order of addition over [first, first + length), branch-free (session
/// 8: the search for a list's horizon was a sixth of a query, mostly mispredicted branches).
template <class Posting>
const Posting* first_at_or_above(const Posting* first, std::size_t length, std::uint32_t added) {
  if (length == 0) return first;
  while (length > 1) {  // the answer lies in [first, first + length]
    const std::size_t half = length / 2;
    first = first[half].added < added ? first + half : first;
    length -= half;
  }
  return first + (first->added < added);
}

/// The first posting of `list` at or above `added`, searched from `from` (the previous query's
/// answer, session 9): successive queries' horizons lie at most a few postings apart (the
/// reused ones did not move at all at 10^4), so a few steps from there replace the binary search over the whole list (41 % of a query's samples at
/// 10^5, its loads missing the cache); beyond kSteps the rest is searched as before.
template <class Posting>
std::size_t horizon_from(const std::vector<Posting>& list, std::size_t from, std::uint32_t added) {
  constexpr int kSteps = 4;
  const Posting* p = list.data();
  const std::size_t n = list.size();
  std::size_t k = std::min(from, n);
  if (k < n && p[k].added < added) {  // forward
    for (int step = 0; step < kSteps; ++step) {
      if (++k == n || p[k].added >= added) return k;
    }
    return std::size_t(first_at_or_above(p + k, n - k, added) - p);
  }
  for (int step = 0; step < kSteps; ++step) {  // backward (or already there)
    if (k == 0 || p[k - 1].added < added) return k;
    --k;
  }
  return std::size_t(first_at_or_above(p, k, added) - p);
}

}  // namespace

std::uint32_t TagIndex::SlotMap::find(std::uint64_t tag) const {
  if (entries_.empty()) return kNoList;
  const std::size_t mask = entries_.size() - 1;
  for (std::size_t k = mix64(tag) & mask;; k = (k + 1) & mask) {  // load <= 1/2: ends
    const Entry& e = entries_[k];
    if (e.list == kNoList || e.tag == tag) return e.list;
  }
}

std::pair<std::uint32_t, bool> TagIndex::SlotMap::try_emplace(std::uint64_t tag,
                                                              std::uint32_t list) {
  if (2 * (size_ + 1) > entries_.size()) grow();
  const std::size_t mask = entries_.size() - 1;
  for (std::size_t k = mix64(tag) & mask;; k = (k + 1) & mask) {
    Entry& e = entries_[k];
    if (e.list != kNoList && e.tag != tag) continue;
    if (e.list != kNoList) return {e.list, false};
    e = {tag, list};
    ++size_;
    return {list, true};
  }
}

void TagIndex::SlotMap::grow() {
  std::vector<Entry> old(std::max<std::size_t>(16, 2 * entries_.size()));
  std::swap(old, entries_);
  size_ = 0;
  for (const Entry& e : old) {
    if (e.list != kNoList) try_emplace(e.tag, e.list);
  }
}

std::uint32_t TagIndex::slot_of(std::uint64_t tag, std::size_t antenna) const {
  return antennas_[antenna].slot.find(tag);
}

std::size_t TagIndex::postings() const {
  std::size_t n = 0;
  for (const AntennaLists& a : antennas_) n += a.postings;
  return n;
}

std::uint32_t TagIndex::append(std::size_t index, const Fingerprint& f) {
  if (!fingerprint_.empty() && index <= fingerprint_.back()) {
    throw std::invalid_argument("TagIndex: fingerprints must be added in order");
  }
  if (index > std::size_t{0xfffffffeu}) throw std::invalid_argument("TagIndex: index >= 2^32 - 1");
  if (antennas_.size() < f.antennas.size()) antennas_.resize(f.antennas.size());
  const auto added = std::uint32_t(fingerprint_.size());
  version_ = next_version();
  fingerprint_.push_back(std::uint32_t(index));
  travel_.push_back(f.odometry.travel_m);
  return added;
}

void TagIndex::post(AntennaLists& to, std::uint32_t added, const SparseCounts& v) const {
  const double length = norm(v);
  if (!(length > 0.0)) return;
  for (const TagWeight& e : v) {
    const double w = e.weight / length;
    if (w < min_weight_) continue;
    const auto [list, fresh] = to.slot.try_emplace(e.tag.value, std::uint32_t(to.lists.size()));
    if (fresh) to.lists.emplace_back();
    to.lists[list].push_back({added, float(w)});
    ++to.postings;
  }
}

void TagIndex::add(std::size_t index, const Fingerprint& f) {
  const std::uint32_t added = append(index, f);
  for (std::size_t a = 0; a < f.antennas.size(); ++a) post(antennas_[a], added, f.antennas[a]);
}

void TagIndex::add_all(const std::vector<Fingerprint>& combined,
                       const std::vector<std::size_t>& which) {
  if (which.empty()) return;
  if (!std::is_sorted(which.begin(), which.end()) ||
      std::adjacent_find(which.begin(), which.end()) != which.end()) {
    throw std::invalid_argument("TagIndex: fingerprints must be added in order");
  }
  const std::uint32_t first = append(which.front(), combined.at(which.front()));
  for (std::size_t n = 1; n < which.size(); ++n) append(which[n], combined.at(which[n]));
  // Each antenna's lists receive the fingerprints in the order add() would give them.
  tbb::parallel_for(std::size_t{0}, antennas_.size(), [&](std::size_t a) {
    for (std::size_t n = 0; n < which.size(); ++n) {
      const Fingerprint& f = combined[which[n]];
      if (a < f.antennas.size()) post(antennas_[a], first + std::uint32_t(n), f.antennas[a]);
    }
  });
}

std::vector<std::size_t> TagIndex::query(const Fingerprint& f, std::size_t horizon,
                                         const IndexQuery& q, Scratch& scratch) const {
  std::vector<float>& score = scratch.score;
  std::vector<std::uint32_t>& touched = scratch.touched;
  // Each added fingerprint enters `touched` at most once: sized once, filled by a count
  // (session 8: branch-free, as most postings hit a score already touched). Every posting
  // writes at touched[count] before the count moves, so once all fingerprints are touched the
  // write lands one past them: one spare slot.
  if (score.size() < fingerprint_.size()) score.resize(fingerprint_.size(), 0.0f);
  if (touched.size() < fingerprint_.size() + 1) touched.resize(fingerprint_.size() + 1);
  std::size_t count = 0;
  // Added fingerprints below the horizon: a prefix of the order of addition.
  const auto below = std::uint32_t(
      std::lower_bound(fingerprint_.begin(), fingerprint_.end(), horizon) - fingerprint_.begin());
  constexpr float kTiny = std::numeric_limits<float>::min();  // a touched score stays > 0
  // The previous query's cursors, valid while the index is unchanged (entry order: antenna,
  // then tag, as the loop below visits them).
  if (scratch.version != version_) scratch.previous.clear();
  std::vector<Cursor>& current = scratch.current;
  std::vector<float>& weight = scratch.weight;
  current.clear();
  weight.clear();
  constexpr std::uint32_t kUnknown = 0xffffffffu;  // an entry the previous query did not have
  // Three passes over the entries (session 9): the slots, the horizons, the postings. A list
  // new to the query is cold; with its lookup and horizon search between long posting loops
  // their cache misses came one after another, in passes of their own they overlap.
  std::size_t seen = 0;  // previous cursors before the current entry
  const std::vector<Cursor>& previous = scratch.previous;
  for (std::size_t a = 0; a < std::min(f.antennas.size(), antennas_.size()); ++a) {
    const double length = norm(f.antennas[a]);
    if (!(length > 0.0)) continue;
    for (const TagWeight& e : f.antennas[a]) {
      const double w_ia = e.weight / length;
      if (w_ia < min_weight_) continue;
      const auto here = std::pair(std::uint32_t(a), e.tag.value);
      while (seen < previous.size() &&
             std::pair(previous[seen].antenna, previous[seen].tag) < here) {
        ++seen;
      }
      const bool again = seen < previous.size() && previous[seen].antenna == here.first &&
                         previous[seen].tag == here.second;
      current.push_back({.tag = e.tag.value, .antenna = std::uint32_t(a),
                         .slot = again ? previous[seen].slot : slot_of(e.tag.value, a),
                         .end = again ? previous[seen].end : kUnknown});
      weight.push_back(float(w_ia));
    }
  }
  for (Cursor& c : current) {
    if (c.slot == kNoList) continue;
    const List& postings = antennas_[c.antenna].lists[c.slot];
    c.end = std::uint32_t(
        c.end != kUnknown
            ? horizon_from(postings, c.end, below)
            : std::size_t(first_at_or_above(postings.data(), postings.size(), below) -
                          postings.data()));
  }
  for (std::size_t n = 0; n < current.size(); ++n) {
    const Cursor& c = current[n];
    if (c.slot == kNoList) continue;
    const Posting* first_posting = antennas_[c.antenna].lists[c.slot].data();
    const Posting* end = first_posting + c.end;
    const Posting* begin =
        end - std::min<std::ptrdiff_t>(end - first_posting, std::ptrdiff_t(q.max_posting));
    const float w = weight[n];
    for (auto p = begin; p != end; ++p) {
      float& s = score[p->added];
      touched[count] = p->added;
      count += s == 0.0f;
      s += std::max(w * p->weight, kTiny);
    }
  }
  // The order of addition is the order of the fingerprints: ties by the smaller j.
  const auto better = [&](std::uint32_t x, std::uint32_t y) {
    return score[x] != score[y] ? score[x] > score[y] : x < y;
  };
  // Only scores >= q.min_score can be taken (the greedy pass below stops at the first lower
  // one), so the others are set aside before sorting: the same partners from a shorter sort.
  const auto first = touched.begin();
  const auto last = touched.begin() + std::ptrdiff_t(count);
  const auto passing = std::partition(first, last, [&](std::uint32_t j) {
    return double(score[j]) >= q.min_score;
  });
  const auto eligible = std::size_t(passing - first);
  // Greedy over the best m (doubled until q.count partners are taken or all are seen).
  std::vector<std::size_t> taken;  // added order
  std::size_t m = std::min(eligible, std::max<std::size_t>(8 * q.count, 64));
  for (;;) {
    std::partial_sort(first, first + std::ptrdiff_t(m), passing, better);
    taken.clear();
    for (std::size_t k = 0; k < m && taken.size() < q.count; ++k) {
      const double d = travel_[touched[k]];
      const bool apart = std::all_of(taken.begin(), taken.end(), [&](std::size_t o) {
        return std::abs(travel_[o] - d) >= q.visit_window_m;
      });
      if (apart) taken.push_back(touched[k]);
    }
    if (taken.size() == q.count || m == eligible) break;
    m = std::min(eligible, 2 * m);
  }
  for (auto j = first; j != last; ++j) score[*j] = 0.0f;
  std::swap(scratch.previous, scratch.current);
  scratch.version = version_;
  std::vector<std::size_t> out;
  out.reserve(taken.size());
  for (const std::size_t k : taken) out.push_back(fingerprint_[k]);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::size_t> TagIndex::query(const Fingerprint& f, std::size_t horizon,
                                         const IndexQuery& q) {
  return query(f, horizon, q, scratch_);
}

IndexQuery index_query(const FingerprintConfig& config) {
  return {.count = config.index_candidates_per_query,
          .max_posting = config.index_max_posting,
          .visit_window_m = config.index_visit_window_m,
          .min_score = config.index_min_score};
}

bool is_indexed(std::size_t i, const FingerprintConfig& config) {
  return config.search == CandidateSearch::kExhaustive || i % config.index_stride == 0;
}

bool is_posted(std::size_t j, const FingerprintConfig& config) {
  return is_indexed(j, config) && j % config.index_coarse_stride == 0;
}

namespace {

std::vector<double> antenna_norms(const Fingerprint& f) {
  std::vector<double> out;
  out.reserve(f.antennas.size());
  for (const SparseCounts& a : f.antennas) out.push_back(norm(a));
  return out;
}

/// summed_cosine(a, b) with a's antenna norms given (refine_partners compares one query with
/// up to 3 x partners neighbours, so a's norms are formed once). The cosine of Eq. (5) per
/// antenna, bitwise as cosine_similarity forms it.
double summed_cosine_with(const Fingerprint& a, const std::vector<double>& a_norm,
                          const Fingerprint& b) {
  double s = 0.0;
  for (std::size_t k = 0; k < std::min(a.antennas.size(), b.antennas.size()); ++k) {
    const SparseCounts& x = a.antennas[k];
    const SparseCounts& y = b.antennas[k];
    s += x.empty() || y.empty() ? 0.0 : sparse_dot(x, y) / (a_norm[k] * norm(y));
  }
  return s;
}

}  // namespace

double summed_cosine(const Fingerprint& a, const Fingerprint& b) {
  return summed_cosine_with(a, antenna_norms(a), b);
}

std::vector<std::size_t> refine_partners(const std::vector<Fingerprint>& combined, std::size_t i,
                                         std::vector<std::size_t> coarse, std::size_t horizon,
                                         const FingerprintConfig& config) {
  const std::size_t s = config.index_coarse_stride;
  if (s <= 1) return coarse;
  const std::vector<double> i_norm = antenna_norms(combined[i]);
  for (std::size_t& c : coarse) {
    double best = summed_cosine_with(combined[i], i_norm, combined[c]);
    const std::size_t first = c >= s - 1 ? c - (s - 1) : 0;
    const std::size_t last = std::min(c + (s - 1), horizon - 1);  // c < horizon
    std::size_t pick = c;
    for (std::size_t j = first; j <= last; ++j) {
      if (j == c || !is_indexed(j, config)) continue;
      const double score = summed_cosine_with(combined[i], i_norm, combined[j]);
      if (score > best || (score == best && j < pick)) {
        best = score;
        pick = j;
      }
    }
    c = pick;
  }
  std::sort(coarse.begin(), coarse.end());
  coarse.erase(std::unique(coarse.begin(), coarse.end()), coarse.end());
  return coarse;
}

std::vector<std::size_t> candidate_partners(const std::vector<Fingerprint>& combined,
                                            std::size_t i, TagIndex& index,
                                            const FingerprintConfig& config) {
  const std::size_t horizon = loop_horizon(combined, i, config.min_loop_travel_m);
  if (config.search == CandidateSearch::kInvertedIndex) {
    if (!is_indexed(i, config) || horizon == 0) return {};
    return refine_partners(combined, i, index.query(combined[i], horizon, index_query(config)),
                           horizon, config);
  }
  std::vector<std::size_t> out(horizon);
  for (std::size_t j = 0; j < horizon; ++j) out[j] = j;
  return out;
}

std::vector<std::pair<std::size_t, std::size_t>> candidate_pairs(
    const std::vector<Fingerprint>& combined, const FingerprintConfig& config) {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  if (config.search == CandidateSearch::kExhaustive) {
    TagIndex unused;
    for (std::size_t i = 0; i < combined.size(); ++i) {
      for (const std::size_t j : candidate_partners(combined, i, unused, config)) {
        pairs.emplace_back(i, j);
      }
    }
    return pairs;
  }
  // Every query reads only postings below its horizon (< i), so one index over all
  // fingerprints answers each exactly as the growing index of the online mode does.
  TagIndex index(config.index_min_weight);
  std::vector<std::size_t> posted;
  for (std::size_t i = 0; i < combined.size(); ++i) {
    if (is_posted(i, config)) posted.push_back(i);
  }
  index.add_all(combined, posted);
  const IndexQuery query = index_query(config);
  std::vector<std::vector<std::size_t>> partners(combined.size());
  tbb::enumerable_thread_specific<TagIndex::Scratch> scratches;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, combined.size(), 1024), [&](const auto& r) {
    TagIndex::Scratch& scratch = scratches.local();
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      if (!is_indexed(i, config)) continue;
      const std::size_t horizon = loop_horizon(combined, i, config.min_loop_travel_m);
      if (horizon == 0) continue;
      partners[i] = refine_partners(combined, i, index.query(combined[i], horizon, query, scratch),
                                    horizon, config);
    }
  });
  for (std::size_t i = 0; i < combined.size(); ++i) {
    for (const std::size_t j : partners[i]) pairs.emplace_back(i, j);
  }
  return pairs;
}

std::vector<LoopCandidate> classify_pairs(
    const std::vector<Fingerprint>& combined,
    const std::vector<std::pair<std::size_t, std::size_t>>& pairs, const LoopModel& model,
    const FingerprintConfig& config) {
  std::vector<double> posterior(pairs.size(), 0.0);
  const std::size_t dim = model.classifier.dim();
  // A pair is kept at p >= cut; one surely below (most pairs: session 10) keeps p = 0.
  const double cut = std::max(0.5, config.posterior_threshold);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pairs.size(), 256), [&](const auto& r) {
    std::vector<double> m(dim);
    for (std::size_t p = r.begin(); p != r.end(); ++p) {
      pair_features(combined[pairs[p].first], combined[pairs[p].second], m);
      model.scaler.apply(m);
      if (!model.classifier.surely_below(m, cut)) posterior[p] = model.classifier.posterior(m);
    }
  });
  std::vector<LoopCandidate> out;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    // LC+ must win the vote (a tie counts as LC+) and reach theta_p.
    if (posterior[p] >= 0.5 && posterior[p] >= config.posterior_threshold) {
      out.push_back({pairs[p].first, pairs[p].second, posterior[p]});
    }
  }
  return out;
}

std::vector<LoopCandidate> supported_candidates(const std::vector<LoopCandidate>& candidates,
                                                const std::vector<Fingerprint>& combined,
                                                const FingerprintConfig& config) {
  if (config.support_min == 0) return candidates;
  const auto travel = [&](std::size_t k) { return combined.at(k).odometry.travel_m; };
  std::vector<std::size_t> order(candidates.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::pair(travel(candidates[a].i), a) < std::pair(travel(candidates[b].i), b);
  });
  std::vector<std::uint8_t> keep(candidates.size(), 0);
  std::size_t lo = 0;
  for (std::size_t n = 0; n < order.size(); ++n) {
    const LoopCandidate& c = candidates[order[n]];
    const double d = travel(c.i);
    while (d - travel(candidates[order[lo]].i) > config.support_max_offset_m) ++lo;
    const Pose2& pi = combined[c.i].odometry.pose;
    const Pose2& pj = combined[c.j].odometry.pose;
    std::size_t support = 0;
    for (std::size_t m = lo; m < order.size() && support < config.support_min; ++m) {
      const LoopCandidate& o = candidates[order[m]];
      const double offset = travel(o.i) - d;
      if (offset > config.support_max_offset_m) break;
      if (std::abs(offset) < config.support_min_offset_m) continue;
      const Vec2 along_i = pi.between(combined[o.i].odometry.pose).translation();
      const Vec2 along_j = pj.between(combined[o.j].odometry.pose).translation();
      if ((along_i - along_j).norm() <= config.support_tolerance_m) ++support;
    }
    keep[order[n]] = support >= config.support_min;
  }
  std::vector<LoopCandidate> out;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    if (keep[k]) out.push_back(candidates[k]);
  }
  return out;
}

std::vector<LoopCandidate> screen_candidates(const std::vector<LoopCandidate>& candidates,
                                             const std::vector<Fingerprint>& combined,
                                             const FingerprintConfig& config) {
  std::vector<Screened> sorted;
  sorted.reserve(candidates.size());
  for (const LoopCandidate& c : candidates) {
    sorted.push_back({c, distinct_tags(combined.at(c.i)),
                      summed_cosine(combined.at(c.i), combined.at(c.j))});
  }
  const auto travel = [&](const Screened& s) { return combined[s.c.i].odometry.travel_m; };
  std::sort(sorted.begin(), sorted.end(), [&](const Screened& a, const Screened& b) {
    return std::pair(travel(a), a.c) < std::pair(travel(b), b.c);
  });
  std::vector<LoopCandidate> kept;
  std::size_t lo = 0;
  for (std::size_t c = 0; c < sorted.size(); ++c) {
    const double d = travel(sorted[c]);
    while (d - travel(sorted[lo]) > config.screening_window_m) ++lo;
    bool best = true;
    for (std::size_t o = lo; o < sorted.size() && best; ++o) {
      if (travel(sorted[o]) - d > config.screening_window_m) break;
      if (o != c && !beats(sorted[c], sorted[o])) best = false;
    }
    if (best) kept.push_back(sorted[c].c);
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

}  // namespace rfidslam::fingerprints
