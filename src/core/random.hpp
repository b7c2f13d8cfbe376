#pragma once
// The one random engine of slamtune. Every stochastic component takes a seed and owns an Rng,
// so a given seed reproduces a study exactly; nothing reads a global or time-based seed.

#include <cstdint>
#include <random>

namespace slamtune {

using Rng = std::mt19937_64;

// Derives an independent stream from a base seed and a stream index (splitmix64 finaliser), so
// "repeat 3 of trial 17" gets a seed that depends on nothing but those numbers.
std::uint64_t derive_seed(std::uint64_t base, std::uint64_t stream);

}  // namespace slamtune
