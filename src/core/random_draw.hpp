#pragma once
// Portable draws from an Rng. The std:: distributions are implementation-defined, so the same
// seed could give another study on another standard library; these are fixed formulas, so a
// seed reproduces a search everywhere.

#include <cstdint>

#include "core/random.hpp"

namespace slamtune {

// Uniform in [0, 1) with 53 random bits.
double draw_unit(Rng& rng);
// Uniform integer in [0, n), without modulo bias (Lemire's rejection). n must be > 0.
std::uint64_t draw_index(Rng& rng, std::uint64_t n);
// Standard normal (Box-Muller, one value per call).
double draw_normal(Rng& rng);

}  // namespace slamtune
