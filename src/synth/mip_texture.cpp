#include "synth/mip_texture.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace slamtune::synth {

bool is_power_of_two(int n) {
  return n > 0 && (n & (n - 1)) == 0;
}

MipTexture::MipTexture(int width, int height, std::vector<float> texels) {
  if (!is_power_of_two(width) || !is_power_of_two(height) ||
      texels.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw std::invalid_argument("MipTexture: dimensions must be powers of two matching the data");
  Level base;
  base.width = width;
  base.height = height;
  base.texels = std::move(texels);
  levels_.push_back(std::move(base));
  // Each level averages 2x2 texels of the one above (box filter), down to 1 texel.
  while (levels_.back().width > 1 || levels_.back().height > 1) {
    const Level& fine = levels_.back();
    Level coarse;
    coarse.width = std::max(fine.width / 2, 1);
    coarse.height = std::max(fine.height / 2, 1);
    coarse.texels.resize(static_cast<std::size_t>(coarse.width) * coarse.height);
    const int dx = fine.width > 1 ? 1 : 0;
    const int dy = fine.height > 1 ? 1 : 0;
    for (int y = 0; y < coarse.height; ++y) {
      for (int x = 0; x < coarse.width; ++x) {
        const int fx = x * (dx + 1);
        const int fy = y * (dy + 1);
        const auto at = [&](int xx, int yy) {
          return fine.texels[static_cast<std::size_t>(yy) * fine.width + xx];
        };
        coarse.texels[static_cast<std::size_t>(y) * coarse.width + x] =
            0.25f * (at(fx, fy) + at(fx + dx, fy) + at(fx, fy + dy) + at(fx + dx, fy + dy));
      }
    }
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
  return l.texels[static_cast<std::size_t>(y & l.y_mask) * l.width + (x & l.x_mask)];
}

float MipTexture::bilinear(const Level& level, float u, float v) const {
  // Texel centres at half-integers: shift so that floor() finds the lower-left centre.
  const float x = u * level.scale - 0.5f;
  const float y = v * level.scale - 0.5f;
  const float fx = std::floor(x);
  const float fy = std::floor(y);
  const float ax = x - fx;
  const float ay = y - fy;
  const int x0 = static_cast<int>(fx) & level.x_mask;
  const int y0 = static_cast<int>(fy) & level.y_mask;
  const int x1 = (x0 + 1) & level.x_mask;
  const int y1 = (y0 + 1) & level.y_mask;
  const float* row0 = level.texels.data() + static_cast<std::size_t>(y0) * level.width;
  const float* row1 = level.texels.data() + static_cast<std::size_t>(y1) * level.width;
  const float top = row0[x0] + ax * (row0[x1] - row0[x0]);
  const float bottom = row1[x0] + ax * (row1[x1] - row1[x0]);
  return top + ay * (bottom - top);
}

float MipTexture::sample_lod(float u, float v, float lod) const {
  const float max_level = static_cast<float>(levels_.size() - 1);
  lod = std::clamp(lod, 0.0f, max_level);
  const auto lower = static_cast<std::size_t>(lod);
  const float blend = lod - static_cast<float>(lower);
  const float a = bilinear(levels_[lower], u, v);
  if (blend <= 1e-3f || lower + 1 >= levels_.size()) return a;
  const float b = bilinear(levels_[lower + 1], u, v);
  return a + blend * (b - a);
}

float MipTexture::sample(float u, float v, float dudx, float dvdx, float dudy, float dvdy) const {
  const float len_x = std::sqrt(dudx * dudx + dvdx * dvdx);
  const float len_y = std::sqrt(dudy * dudy + dvdy * dvdy);
  const float major = std::max(len_x, len_y);
  const float minor = std::max(std::min(len_x, len_y), 1e-6f);
  // Up to 4 taps along the long axis of the footprint; the level follows the remaining width.
  const int taps = std::clamp(static_cast<int>(std::ceil(major / minor - 0.01f)), 1, 4);
  const float width = std::max(major / static_cast<float>(taps), minor);
  const float lod = width > 1.0f ? std::log2(width) : 0.0f;
  if (taps == 1) return sample_lod(u, v, lod);
  const float step_u = (len_x >= len_y ? dudx : dudy) / static_cast<float>(taps);
  const float step_v = (len_x >= len_y ? dvdx : dvdy) / static_cast<float>(taps);
  float total = 0.0f;
  for (int i = 0; i < taps; ++i) {
    const float offset = static_cast<float>(i) - 0.5f * static_cast<float>(taps - 1);
    total += sample_lod(u + offset * step_u, v + offset * step_v, lod);
  }
  return total / static_cast<float>(taps);
}

}  // namespace slamtune::synth
