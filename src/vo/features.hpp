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

inline int descriptor_distance(const Descriptor& a, const Descriptor& b) {
  return std::popcount(a[0] ^ b[0]) + std::popcount(a[1] ^ b[1]) + std::popcount(a[2] ^ b[2]) +
         std::popcount(a[3] ^ b[3]);
}

}  // namespace slamtune::vo
