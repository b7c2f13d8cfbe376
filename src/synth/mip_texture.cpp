#include "synth/mip_texture.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace slamtune::synth {

bool is_power_of_two(int n) {
  return n > 0 && (n & (n - 1)) == 0;
}

template <typename Quantise>
void MipTexture::store(Level& level, const std::vector<float>& values, Quantise quantise) {
  const auto log2 = [](int n) { return std::countr_zero(static_cast<unsigned>(n)); };
  level.block_row_shift = log2(level.width * kBlock);
  if (level.width >= kBlock && level.height >= kBlock) {  // 8x8 blocks of 64 texels
    level.row_shift = 3;
    level.block_shift = 6;
  } else {  // row-major
    level.row_shift = log2(level.width);
    level.block_shift = 3;
  }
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

}  // namespace slamtune::synth
