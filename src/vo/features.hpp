#pragma once
// ORB keypoints and their 256-bit binary descriptors.

#include <array>
#include <bit>
#include <cstdint>
#include <vector>

namespace slamtune::vo {

struct KeyPoint {
  float x = 0.0f;  // level-0 pixel coordinates
  float y = 0.0f;
  float angle = 0.0f;     // orientation, radians
  float response = 0.0f;  // FAST score
  int octave = 0;         // pyramid level it was found at
};

using Descriptor = std::array<std::uint64_t, 4>;

// Bits set in a 64-bit word. Baseline x86-64 has no popcnt instruction, so std::popcount there
// becomes a call into libgcc for every word (it showed up in profiles of the matchers); the
// inline bit-slicing count below needs no call and no special compiler flags.
inline int popcount64(std::uint64_t x) {
#if (defined(__x86_64__) || defined(__i386__)) && !defined(__POPCNT__)
  x = x - ((x >> 1) & 0x5555555555555555ull);
  x = (x & 0x3333333333333333ull) + ((x >> 2) & 0x3333333333333333ull);
  x = (x + (x >> 4)) & 0x0f0f0f0f0f0f0f0full;
  return static_cast<int>((x * 0x0101010101010101ull) >> 56);
#else
  return std::popcount(x);
#endif
}

inline int descriptor_distance(const Descriptor& a, const Descriptor& b) {
  return popcount64(a[0] ^ b[0]) + popcount64(a[1] ^ b[1]) + popcount64(a[2] ^ b[2]) +
         popcount64(a[3] ^ b[3]);
}

}  // namespace slamtune::vo
