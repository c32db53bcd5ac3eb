#pragma once
// Portable random transforms: std::mt19937_64 is fully specified by the standard, but the
// std:: distributions are not, so results from them differ between standard libraries. These
// transforms make a seed give the same numbers on every platform.
#include <cmath>
#include <cstdint>
#include <random>

#include "mavoid/geometry/vec.hpp"

namespace mavoid::geometry {

using Rng = std::mt19937_64;

// Uniform in [0, 1) from the top 53 bits.
inline double uniform01(Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
inline double uniform(Rng& rng, double lo, double hi) { return lo + (hi - lo) * uniform01(rng); }
// Standard normal by Box-Muller.
inline double standard_normal(Rng& rng) {
  const double u1 = 1.0 - uniform01(rng);  // (0, 1]
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

// Seed of an independent stream (wind, sensors, ...) drawn from one experiment seed, so that
// adding a consumer of random numbers to one component does not change the others' numbers.
// SplitMix64 finaliser (Steele, Lea and Flood, "Fast splittable pseudorandom number
// generators", OOPSLA 2014).
inline std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace mavoid::geometry
