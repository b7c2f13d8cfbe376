#pragma once
// A tiling grey-level texture with a mip-map pyramid, sampled with trilinear filtering and a few
// anisotropic taps, so a surface 80 m away or seen at a grazing angle (the road) is averaged
// over its pixel footprint instead of aliasing into noise.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace slamtune::synth {

class MipTexture {
 public:
  MipTexture() = default;
  // `texels` row-major grey levels (rounded and clamped to 0..255), width and height powers of
  // two (the texture repeats in both directions).
  MipTexture(int width, int height, std::vector<float> texels);

  int width() const { return levels_.empty() ? 0 : levels_[0].width; }
  int height() const { return levels_.empty() ? 0 : levels_[0].height; }
  bool empty() const { return levels_.empty(); }

  // Texture value at (u, v) in level-0 texel units (any real number; wraps), filtered over the
  // parallelogram spanned by the derivatives of (u, v) across one pixel in x and in y.
  float sample(float u, float v, float dudx, float dvdx, float dudy, float dvdy) const;
  // Trilinear sample at an explicit level of detail (0 = full resolution).
  float sample_lod(float u, float v, float lod) const;

  float texel(int level, int x, int y) const;

 private:
  struct Level {
    int width = 0;
    int height = 0;
    int x_mask = 0;
    int y_mask = 0;
    float scale = 1.0f;  // 1 / 2^level: level-0 texel units to this level's
    // Grey levels in 8 bits: a quarter of the memory of floats, so more of the textures a
    // frame touches stay in cache (texture fetches dominate the rendering time).
    // Stored in 8x8 blocks of 64 bytes (one cache line) when both sides allow it: the four
    // texels of a bilinear fetch, and those of neighbouring pixels, then mostly share a line.
    std::vector<std::uint8_t> texels;
    bool blocked = false;
    int blocks_per_row = 0;
    std::size_t index(int x, int y) const {
      if (!blocked) return static_cast<std::size_t>(y) * width + x;
      return (static_cast<std::size_t>(y >> 3) * blocks_per_row + (x >> 3)) * 64 +
             static_cast<std::size_t>((y & 7) * 8 + (x & 7));
    }
  };
  static constexpr int kBlock = 8;
  template <typename Quantise>
  static void store(Level& level, const std::vector<float>& values, Quantise quantise);
  float bilinear(const Level& level, float u, float v) const;

  std::vector<Level> levels_;
};

bool is_power_of_two(int n);

}  // namespace slamtune::synth
