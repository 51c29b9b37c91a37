// Seeded randomness: every random choice in the project goes through an Rng made here, so the
// same seed gives bit-identical output on the same build.
#pragma once

#include <cstdint>
#include <random>
#include <string_view>

namespace rfidslam {

using Rng = std::mt19937_64;

/// SplitMix64 finaliser: a well-mixed 64-bit hash of x.
std::uint64_t mix64(std::uint64_t x);

/// Seed of sub-run `index` of a sweep with master seed `master` (independent streams).
std::uint64_t derive_seed(std::uint64_t master, std::uint64_t index);

/// Seed of a named component (e.g. "laser", "uhf") of a run, so that adding a sensor does not
/// change the random numbers another sensor draws.
std::uint64_t derive_seed(std::uint64_t master, std::string_view stream_name);

/// A generator seeded from derive_seed(master, stream_name).
Rng make_rng(std::uint64_t master, std::string_view stream_name);

}  // namespace rfidslam
