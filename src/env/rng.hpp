#pragma once
#include <algorithm>
#include <cstdint>
#include <random>
#include <span>

namespace ffr {

/// SplitMix64 finaliser: spreads seeds so that nearby integers give unrelated streams.
inline std::uint64_t mix_seed(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// The seed of one episode of one world of a run: a pure function of its coordinates, so
/// results do not depend on how worlds are spread over threads.
inline std::uint64_t episode_seed(std::uint64_t run_seed, std::uint64_t world, std::uint64_t episode) {
  return mix_seed(mix_seed(mix_seed(run_seed) ^ world) ^ episode);
}

using Rng = std::mt19937_64;

/// Uniform double in [lo, hi) drawn from the raw generator output, so the sequence is the
/// same with every standard library (std::uniform_real_distribution is not portable).
inline double uniform(Rng& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// Uniform integer in [0, count), count > 0, from uniform(), portable for the same reason
/// (std::uniform_int_distribution is not).
inline int uniform_index(Rng& rng, int count) {
  return std::min(static_cast<int>(uniform(rng, 0, count)), count - 1);
}

/// Standard normal by Box-Muller on uniform(), portable for the same reason.
double standard_normal(Rng& rng);

/// Fisher-Yates shuffle on uniform(), portable for the same reason (std::shuffle is not).
void shuffle(std::span<int> items, Rng& rng);

}  // namespace ffr
