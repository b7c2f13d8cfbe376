#pragma once
// Four lanes of floats and of comparison masks (0 or -1) as GCC/Clang vector extensions: plain
// arithmetic operators that compile to SSE2 (baseline x86-64) or the target's equivalent, for
// the ray caster's loops over four rays at once.

#include <cstdint>

namespace slamtune::synth {

using F4 = float __attribute__((vector_size(16)));
using I4 = std::int32_t __attribute__((vector_size(16)));

inline bool none(const I4& mask) {
  return (mask[0] | mask[1] | mask[2] | mask[3]) == 0;
}

}  // namespace slamtune::synth
