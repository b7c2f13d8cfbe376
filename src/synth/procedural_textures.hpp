#pragma once
// Procedural grey-level textures for the street, made to be corner-rich at several scales (so
// FAST corners and ORB descriptors find structure on every pyramid level): multi-octave value
// noise, "dead leaves" clutter of overlapping rectangles and discs (whose size distribution is
// scale invariant, like natural images), bricks, paving slabs, asphalt grain with stones.
// All tile seamlessly and depend only on the seed.

#include <cstdint>
#include <vector>

#include "synth/mip_texture.hpp"

namespace slamtune::synth {

// The kinds of surface the street is made of; each gets its own texture.
enum class Surface : int {
  asphalt = 0,
  paving,
  bricks,
  plaster,
  stone_blocks,
  panels,
  glass,
  door,
  car_paint,
  car_window,
  metal,
  bark,
  foliage,
  count
};
inline constexpr int kSurfaceCount = static_cast<int>(Surface::count);

// A square texture of `size` texels (power of two) for the surface, values in grey levels.
MipTexture make_procedural_texture(Surface surface, int size, std::uint64_t seed);

// A tiling multi-octave value noise in [-1, 1] (exposed for tests and the sky).
class TilingNoise {
 public:
  TilingNoise(int period, std::uint64_t seed) : period_(period), seed_(seed) {}
  TilingNoise(const TilingNoise&) = delete;
  TilingNoise& operator=(const TilingNoise&) = delete;
  // Smooth noise with lattice spacing `cell` texels over a texture of `period` texels.
  float value(float x, float y, int cell) const;
  // Adds amplitude * value(x, y, cell) to every texel of a size x size row-major image (size a
  // multiple of cell): the same numbers as value(), with the interpolation weights tabulated.
  void add_octave(std::vector<float>& texels, int size, int cell, float amplitude) const;

 private:
  // Random lattice values for `cells` x `cells` cells, computed once per lattice size.
  const std::vector<float>& lattice(int cells) const;
  int period_;
  std::uint64_t seed_;
  mutable std::vector<std::vector<float>> lattices_;  // by log2(cells)
};

}  // namespace slamtune::synth
