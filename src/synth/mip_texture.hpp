#pragma once
// A tiling grey-level texture with a mip-map pyramid, sampled with trilinear filtering and a few
// anisotropic taps, so a surface 80 m away or seen at a grazing angle (the road) is averaged
// over its pixel footprint instead of aliasing into noise.

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "synth/lanes4.hpp"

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
  // sample() for four points at once: the footprint analysis (sizes, axis, level of detail) on
  // four lanes, the fetches per lane; each lane gets exactly sample()'s value.
  F4 sample4(F4 u, F4 v, F4 dudx, F4 dvdx, F4 dudy, F4 dvdy) const;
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
    // The index of texel (x, y) is row(y) + column(x), shifts only: blocked, a block row holds
    // width * 8 texels and a block 64, row y & 7 of a block starts at 8 * (y & 7); unblocked
    // (a side under 8), plain row-major order, the same formulas with other shifts. Separable,
    // so a bilinear fetch computes two rows and two columns and needs no branch.
    int block_row_shift = 0;  // log2 of the texels in one row of blocks
    int row_shift = 0;        // log2 of the distance between rows within a block
    int block_shift = 0;      // log2 of the texels in one block (6), or 3 when unblocked
    std::size_t row(int y) const {
      return (static_cast<std::size_t>(y >> 3) << block_row_shift) +
             (static_cast<std::size_t>(y & 7) << row_shift);
    }
    std::size_t column(int x) const {
      return (static_cast<std::size_t>(x >> 3) << block_shift) | static_cast<std::size_t>(x & 7);
    }
    std::size_t index(int x, int y) const { return row(y) + column(x); }
  };
  static constexpr int kBlock = 8;
  template <typename Quantise>
  static void store(Level& level, const std::vector<float>& values, Quantise quantise);
  float bilinear(const Level& level, float u, float v) const;
  static F4 bilinear4(const Level& level, F4 u, F4 v);
  // The mean of sample_lod at (u0, v0) and at (u1, v1), same level of detail: the levels and
  // their blend are chosen once for both taps.
  float sample_lod_pair(float u0, float v0, float u1, float v1, float lod) const;

  std::vector<Level> levels_;
};

bool is_power_of_two(int n);

// The samplers are defined here, inline, so that the ray caster's per-pixel shading compiles
// them into its loop (texture filtering is the largest part of the rendering time).

namespace detail {

// log2 to within ~0.005 for positive normal floats: exponent bits plus a quadratic in the
// mantissa. Plenty for choosing a mip level, and much cheaper than std::log2.
inline float fast_log2(float x) {
  const auto bits = std::bit_cast<std::uint32_t>(x);
  const auto exponent = static_cast<float>(static_cast<int>((bits >> 23) & 255u) - 127);
  const float f = std::bit_cast<float>((bits & 0x7FFFFFu) | 0x3F800000u) - 1.0f;
  return exponent + f * (1.3465f - 0.3465f * f);
}

// fast_log2 on four lanes: the same bit manipulation and quadratic.
inline F4 fast_log2(F4 x) {
  const I4 bits = reinterpret_cast<I4>(x);
  const F4 exponent = __builtin_convertvector(((bits >> 23) & 255) - 127, F4);
  const F4 f = reinterpret_cast<F4>((bits & 0x7FFFFF) | 0x3F800000) - 1.0f;
  return exponent + f * (1.3465f - 0.3465f * f);
}

}  // namespace detail

[[gnu::always_inline]] inline float MipTexture::bilinear(const Level& level, float u,
                                                         float v) const {
  // Texel centres at half-integers: shift so that the floor finds the lower-left centre.
  const float x = u * level.scale - 0.5f;
  const float y = v * level.scale - 0.5f;
  int xi = static_cast<int>(x);
  int yi = static_cast<int>(y);
  xi -= x < static_cast<float>(xi) ? 1 : 0;  // floor for negative coordinates
  yi -= y < static_cast<float>(yi) ? 1 : 0;
  const float ax = x - static_cast<float>(xi);
  const float ay = y - static_cast<float>(yi);
  const int x0 = xi & level.x_mask;
  const int y0 = yi & level.y_mask;
  const int x1 = (x0 + 1) & level.x_mask;
  const int y1 = (y0 + 1) & level.y_mask;
  const std::uint8_t* t = level.texels.data();
  const std::size_t row0 = level.row(y0), row1 = level.row(y1);
  const std::size_t column0 = level.column(x0), column1 = level.column(x1);
  const float a = t[row0 + column0];
  const float b = t[row0 + column1];
  const float c = t[row1 + column0];
  const float d = t[row1 + column1];
  const float top = a + ax * (b - a);
  const float bottom = c + ax * (d - c);
  return top + ay * (bottom - top);
}

// bilinear() on four lanes of one level: the same operations lane by lane.
[[gnu::always_inline]] inline F4 MipTexture::bilinear4(const Level& level, F4 u, F4 v) {
  const F4 x = u * level.scale - 0.5f;
  const F4 y = v * level.scale - 0.5f;
  I4 xi = __builtin_convertvector(x, I4);  // truncation, as static_cast<int>
  I4 yi = __builtin_convertvector(y, I4);
  xi += x < __builtin_convertvector(xi, F4);  // the mask is -1 where floor is one lower
  yi += y < __builtin_convertvector(yi, F4);
  const F4 ax = x - __builtin_convertvector(xi, F4);
  const F4 ay = y - __builtin_convertvector(yi, F4);
  const I4 x0 = xi & level.x_mask;
  const I4 y0 = yi & level.y_mask;
  const I4 x1 = (x0 + 1) & level.x_mask;
  const I4 y1 = (y0 + 1) & level.y_mask;
  const auto row = [&](const I4& yy) {
    return ((yy >> 3) << level.block_row_shift) + ((yy & 7) << level.row_shift);
  };
  const auto column = [&](const I4& xx) { return ((xx >> 3) << level.block_shift) | (xx & 7); };
  const I4 row0 = row(y0), row1 = row(y1), column0 = column(x0), column1 = column(x1);
  const std::uint8_t* t = level.texels.data();
  I4 a, b, c, d;
  for (int l = 0; l < 4; ++l) {
    a[l] = t[row0[l] + column0[l]];
    b[l] = t[row0[l] + column1[l]];
    c[l] = t[row1[l] + column0[l]];
    d[l] = t[row1[l] + column1[l]];
  }
  const F4 fa = __builtin_convertvector(a, F4), fb = __builtin_convertvector(b, F4);
  const F4 fc = __builtin_convertvector(c, F4), fd = __builtin_convertvector(d, F4);
  const F4 top = fa + ax * (fb - fa);
  const F4 bottom = fc + ax * (fd - fc);
  return top + ay * (bottom - top);
}

[[gnu::always_inline]] inline float MipTexture::sample_lod(float u, float v, float lod) const {
  const float max_level = static_cast<float>(levels_.size() - 1);
  lod = std::clamp(lod, 0.0f, max_level);
  const auto lower = static_cast<std::size_t>(lod);
  // Blend two levels only in the middle of the transition (a narrower trilinear band): within
  // 0.35 of a level its own texels are close enough, and one bilinear fetch is half the cost.
  const float blend =
      std::clamp((lod - static_cast<float>(lower) - 0.35f) * (1.0f / 0.3f), 0.0f, 1.0f);
  if (blend <= 0.0f || lower + 1 >= levels_.size()) return bilinear(levels_[lower], u, v);
  if (blend >= 1.0f) return bilinear(levels_[lower + 1], u, v);
  const float a = bilinear(levels_[lower], u, v);
  const float b = bilinear(levels_[lower + 1], u, v);
  return a + blend * (b - a);
}

[[gnu::always_inline]] inline float MipTexture::sample_lod_pair(float u0, float v0, float u1,
                                                                float v1, float lod) const {
  // sample_lod's arithmetic for each tap, its branches taken once.
  const float max_level = static_cast<float>(levels_.size() - 1);
  lod = std::clamp(lod, 0.0f, max_level);
  const auto lower = static_cast<std::size_t>(lod);
  const float blend =
      std::clamp((lod - static_cast<float>(lower) - 0.35f) * (1.0f / 0.3f), 0.0f, 1.0f);
  if (blend <= 0.0f || lower + 1 >= levels_.size()) {
    const Level& level = levels_[lower];
    return 0.5f * (bilinear(level, u0, v0) + bilinear(level, u1, v1));
  }
  const Level& coarse = levels_[lower + 1];
  if (blend >= 1.0f) return 0.5f * (bilinear(coarse, u0, v0) + bilinear(coarse, u1, v1));
  const Level& fine = levels_[lower];
  const float a0 = bilinear(fine, u0, v0), b0 = bilinear(coarse, u0, v0);
  const float a1 = bilinear(fine, u1, v1), b1 = bilinear(coarse, u1, v1);
  return 0.5f * ((a0 + blend * (b0 - a0)) + (a1 + blend * (b1 - a1)));
}

[[gnu::always_inline]] inline float MipTexture::sample(float u, float v, float dudx, float dvdx,
                                                       float dudy, float dvdy) const {
  // Squared lengths of the footprint's axes in texels (no square roots needed).
  const float len2_x = dudx * dudx + dvdx * dvdx;
  const float len2_y = dudy * dudy + dvdy * dvdy;
  // Magnification (the footprint is within one texel, near surfaces): no filtering needed
  // beyond the bilinear one of the finest level.
  if (len2_x <= 1.0f && len2_y <= 1.0f) return bilinear(levels_[0], u, v);
  const bool x_major = len2_x >= len2_y;
  const float major2 = x_major ? len2_x : len2_y;
  const float minor2 = std::max(x_major ? len2_y : len2_x, 1e-12f);
  if (major2 <= 4.0f * minor2) {
    // Nearly round footprint: one trilinear sample at its size.
    return sample_lod(u, v, major2 > 1.0f ? 0.5f * detail::fast_log2(major2) : 0.0f);
  }
  // Elongated footprint (the road, walls at grazing angles): two taps along the long axis, each
  // filtering half of it (or the short axis, if wider).
  const float width2 = std::max(0.25f * major2, minor2);
  const float lod = width2 > 1.0f ? 0.5f * detail::fast_log2(width2) : 0.0f;
  const float step_u = 0.25f * (x_major ? dudx : dudy);
  const float step_v = 0.25f * (x_major ? dvdx : dvdy);
  return sample_lod_pair(u - step_u, v - step_v, u + step_u, v + step_v, lod);
}

[[gnu::always_inline]] inline F4 MipTexture::sample4(F4 u, F4 v, F4 dudx, F4 dvdx, F4 dudy,
                                                     F4 dvdy) const {
  // sample()'s expressions lane by lane (std::max(a, b) is a < b ? b : a).
  const F4 len2_x = dudx * dudx + dvdx * dvdx;
  const F4 len2_y = dudy * dudy + dvdy * dvdy;
  const I4 magnified = (len2_x <= 1.0f) & (len2_y <= 1.0f);
  const I4 x_major = len2_x >= len2_y;
  const F4 major2 = x_major ? len2_x : len2_y;
  const F4 minor_raw = x_major ? len2_y : len2_x;
  const F4 minor2 = minor_raw < 1e-12f ? F4{1e-12f, 1e-12f, 1e-12f, 1e-12f} : minor_raw;
  const I4 nearly_round = major2 <= 4.0f * minor2;
  const F4 quarter_major = 0.25f * major2;
  const F4 width2 = quarter_major < minor2 ? minor2 : quarter_major;
  const F4 size2 = nearly_round ? major2 : width2;  // whose level of detail is wanted
  const F4 lod = size2 > 1.0f ? 0.5f * detail::fast_log2(size2) : F4{};
  const F4 step_u = 0.25f * (x_major ? dudx : dudy);
  const F4 step_v = 0.25f * (x_major ? dvdx : dvdy);
  // The fetches on four lanes too when every lane takes the same path through sample() (the
  // same kind of footprint, mip level and kind of blend), as neighbouring pixels mostly do.
  if (none(~magnified)) return bilinear4(levels_[0], u, v);
  if (none(magnified) && (none(nearly_round) || none(~nearly_round))) {
    // sample_lod's level choice lane by lane (std::clamp(x, lo, hi) is x < lo ? lo : hi < x ?
    // hi : x)
    const float max_level = static_cast<float>(levels_.size() - 1);
    const F4 zero{};
    const F4 clamped_low = lod < 0.0f ? zero : lod;
    const F4 clamped =
        max_level < clamped_low ? F4{max_level, max_level, max_level, max_level} : clamped_low;
    const I4 lower = __builtin_convertvector(clamped, I4);
    const F4 raw = (clamped - __builtin_convertvector(lower, F4) - 0.35f) * (1.0f / 0.3f);
    const F4 blend_low = raw < 0.0f ? zero : raw;
    const F4 blend = 1.0f < blend_low ? F4{1.0f, 1.0f, 1.0f, 1.0f} : blend_low;
    const auto level = static_cast<std::size_t>(lower[0]);
    const auto kind = [&](int l) {  // 0: the lower level only, 1: the upper only, 2: both
      return blend[l] <= 0.0f || level + 1 >= levels_.size() ? 0 : blend[l] >= 1.0f ? 1 : 2;
    };
    const int k = kind(0);
    if (lower[1] == lower[0] && lower[2] == lower[0] && lower[3] == lower[0] && kind(1) == k &&
        kind(2) == k && kind(3) == k) {
      const Level& fine = levels_[level];
      const Level& coarse = levels_[k == 0 ? level : level + 1];
      if (nearly_round[0] != 0) {
        if (k == 0) return bilinear4(fine, u, v);
        if (k == 1) return bilinear4(coarse, u, v);
        const F4 a = bilinear4(fine, u, v), b = bilinear4(coarse, u, v);
        return a + blend * (b - a);
      }
      const F4 u0 = u - step_u, v0 = v - step_v, u1 = u + step_u, v1 = v + step_v;
      if (k != 2) {
        const Level& only = k == 0 ? fine : coarse;
        return 0.5f * (bilinear4(only, u0, v0) + bilinear4(only, u1, v1));
      }
      const F4 a0 = bilinear4(fine, u0, v0), b0 = bilinear4(coarse, u0, v0);
      const F4 a1 = bilinear4(fine, u1, v1), b1 = bilinear4(coarse, u1, v1);
      return 0.5f * ((a0 + blend * (b0 - a0)) + (a1 + blend * (b1 - a1)));
    }
  }
  F4 out;
  for (int l = 0; l < 4; ++l) {
    if (magnified[l] != 0)
      out[l] = bilinear(levels_[0], u[l], v[l]);
    else if (nearly_round[l] != 0)
      out[l] = sample_lod(u[l], v[l], lod[l]);
    else
      out[l] = sample_lod_pair(u[l] - step_u[l], v[l] - step_v[l], u[l] + step_u[l],
                               v[l] + step_v[l], lod[l]);
  }
  return out;
}

}  // namespace slamtune::synth
