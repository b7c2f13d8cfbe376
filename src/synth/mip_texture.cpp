#include "synth/mip_texture.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace slamtune::synth {
namespace {

// log2 to within ~0.005 for positive normal floats: exponent bits plus a quadratic in the
// mantissa. Plenty for choosing a mip level, and much cheaper than std::log2.
float fast_log2(float x) {
  const auto bits = std::bit_cast<std::uint32_t>(x);
  const auto exponent = static_cast<float>(static_cast<int>((bits >> 23) & 255u) - 127);
  const float f = std::bit_cast<float>((bits & 0x7FFFFFu) | 0x3F800000u) - 1.0f;
  return exponent + f * (1.3465f - 0.3465f * f);
}

}  // namespace

bool is_power_of_two(int n) {
  return n > 0 && (n & (n - 1)) == 0;
}

template <typename Quantise>
void MipTexture::store(Level& level, const std::vector<float>& values, Quantise quantise) {
  level.blocked = level.width >= kBlock && level.height >= kBlock;
  level.blocks_per_row = level.width / kBlock;
  level.texels.resize(values.size());
  for (int y = 0; y < level.height; ++y)
    for (int x = 0; x < level.width; ++x)
      level.texels[level.index(x, y)] =
          quantise(values[static_cast<std::size_t>(y) * level.width + x]);
}

MipTexture::MipTexture(int width, int height, std::vector<float> texels) {
  if (!is_power_of_two(width) || !is_power_of_two(height) ||
      texels.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw std::invalid_argument("MipTexture: dimensions must be powers of two matching the data");
  const auto quantise = [](float v) {
    return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
  };
  Level base;
  base.width = width;
  base.height = height;
  store(base, texels, quantise);
  levels_.push_back(std::move(base));
  // Each level averages 2x2 texels of the one above (box filter), down to 1 texel; the averages
  // are taken from the float levels so rounding does not accumulate.
  std::vector<float> fine_values = std::move(texels);
  while (levels_.back().width > 1 || levels_.back().height > 1) {
    const Level& fine = levels_.back();
    Level coarse;
    coarse.width = std::max(fine.width / 2, 1);
    coarse.height = std::max(fine.height / 2, 1);
    std::vector<float> coarse_values(static_cast<std::size_t>(coarse.width) * coarse.height);
    const int dx = fine.width > 1 ? 1 : 0;
    const int dy = fine.height > 1 ? 1 : 0;
    for (int y = 0; y < coarse.height; ++y) {
      for (int x = 0; x < coarse.width; ++x) {
        const int fx = x * (dx + 1);
        const int fy = y * (dy + 1);
        const auto at = [&](int xx, int yy) {
          return fine_values[static_cast<std::size_t>(yy) * fine.width + xx];
        };
        coarse_values[static_cast<std::size_t>(y) * coarse.width + x] =
            0.25f * (at(fx, fy) + at(fx + dx, fy) + at(fx, fy + dy) + at(fx + dx, fy + dy));
      }
    }
    store(coarse, coarse_values, quantise);
    fine_values = std::move(coarse_values);
    levels_.push_back(std::move(coarse));
  }
  for (std::size_t i = 0; i < levels_.size(); ++i) {
    levels_[i].x_mask = levels_[i].width - 1;
    levels_[i].y_mask = levels_[i].height - 1;
    levels_[i].scale = std::ldexp(1.0f, -static_cast<int>(i));
  }
}

float MipTexture::texel(int level, int x, int y) const {
  const Level& l = levels_[static_cast<std::size_t>(level)];
  return static_cast<float>(l.texels[l.index(x & l.x_mask, y & l.y_mask)]);
}

// Inlined into the samplers: this is the innermost loop of the renderer.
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
  const float a = t[level.index(x0, y0)], b = t[level.index(x1, y0)];
  const float c = t[level.index(x0, y1)], d = t[level.index(x1, y1)];
  const float top = a + ax * (b - a);
  const float bottom = c + ax * (d - c);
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

float MipTexture::sample(float u, float v, float dudx, float dvdx, float dudy, float dvdy) const {
  // Squared lengths of the footprint's axes in texels (no square roots needed).
  const float len2_x = dudx * dudx + dvdx * dvdx;
  const float len2_y = dudy * dudy + dvdy * dvdy;
  const bool x_major = len2_x >= len2_y;
  const float major2 = x_major ? len2_x : len2_y;
  const float minor2 = std::max(x_major ? len2_y : len2_x, 1e-12f);
  if (major2 <= 4.0f * minor2) {
    // Nearly round footprint: one trilinear sample at its size.
    return sample_lod(u, v, major2 > 1.0f ? 0.5f * fast_log2(major2) : 0.0f);
  }
  // Elongated footprint (the road, walls at grazing angles): two taps along the long axis, each
  // filtering half of it (or the short axis, if wider).
  const float width2 = std::max(0.25f * major2, minor2);
  const float lod = width2 > 1.0f ? 0.5f * fast_log2(width2) : 0.0f;
  const float step_u = 0.25f * (x_major ? dudx : dudy);
  const float step_v = 0.25f * (x_major ? dvdx : dvdy);
  return 0.5f * (sample_lod(u - step_u, v - step_v, lod) + sample_lod(u + step_u, v + step_v, lod));
}

}  // namespace slamtune::synth
