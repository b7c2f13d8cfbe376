#include "synth/procedural_textures.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/random.hpp"

namespace slamtune::synth {
namespace {

std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return x;
}

float smooth(float t) {
  return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f);
}

// A square canvas that wraps at its edges, with the painting operations the surfaces need.
class Canvas {
 public:
  Canvas(int size, float fill)
      : size_(size), texels_(static_cast<std::size_t>(size) * size, fill) {}
  int size() const { return size_; }
  float& at(int x, int y) {
    const int m = size_ - 1;
    return texels_[static_cast<std::size_t>(y & m) * size_ + (x & m)];
  }
  // Adds fBm noise of amplitude `amplitude` with octaves from `coarsest` down to `finest` texels.
  void add_noise(const TilingNoise& noise, float amplitude, int coarsest, int finest) {
    float norm = 0.0f;
    float a = 1.0f;
    for (int cell = coarsest; cell >= finest; cell /= 2, a *= 0.62f) norm += a;
    a = 1.0f;
    for (int cell = coarsest; cell >= finest; cell /= 2, a *= 0.62f)
      noise.add_octave(texels_, size_, cell, amplitude * a / norm);
  }
  void fill_rect(int x0, int y0, int w, int h, float value, float blend = 1.0f) {
    for (int y = y0; y < y0 + h; ++y)
      for (int x = x0; x < x0 + w; ++x) at(x, y) += blend * (value - at(x, y));
  }
  void fill_disc(float cx, float cy, float r, float value, float blend = 1.0f) {
    const int x0 = static_cast<int>(std::floor(cx - r));
    const int y0 = static_cast<int>(std::floor(cy - r));
    const int x1 = static_cast<int>(std::ceil(cx + r));
    const int y1 = static_cast<int>(std::ceil(cy + r));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const float dx = static_cast<float>(x) + 0.5f - cx;
        const float dy = static_cast<float>(y) + 0.5f - cy;
        // One texel of soft edge keeps the disc from aliasing at level 0.
        const float cover = std::clamp(r - std::sqrt(dx * dx + dy * dy) + 0.5f, 0.0f, 1.0f);
        if (cover > 0.0f) at(x, y) += blend * cover * (value - at(x, y));
      }
  }
  void clamp_values() {
    for (float& t : texels_) t = std::clamp(t, 4.0f, 250.0f);
  }
  MipTexture finish() {
    clamp_values();
    return MipTexture(size_, size_, std::move(texels_));
  }

 private:
  int size_;
  std::vector<float> texels_;
};

// Dead leaves: `count` shapes with sizes from a power law between min_size and max_size,
// painted over each other; a mix of rectangles (corners) and discs (blobs).
void dead_leaves(Canvas& canvas, Rng& rng, int count, float min_size, float max_size, float mean,
                 float spread, float rect_fraction, float blend) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::normal_distribution<float> shade(mean, spread);
  const float ratio = max_size / min_size;
  for (int i = 0; i < count; ++i) {
    // Density proportional to 1/size^3 (scale invariant in area coverage).
    const float u = unit(rng);
    const float size = min_size / std::sqrt(1.0f - u * (1.0f - 1.0f / (ratio * ratio)));
    const float x = unit(rng) * static_cast<float>(canvas.size());
    const float y = unit(rng) * static_cast<float>(canvas.size());
    const float value = shade(rng);
    if (unit(rng) < rect_fraction) {
      const float aspect = 0.4f + 1.6f * unit(rng);
      const int w = std::max(1, static_cast<int>(size * aspect));
      const int h = std::max(1, static_cast<int>(size / aspect));
      canvas.fill_rect(static_cast<int>(x), static_cast<int>(y), w, h, value, blend);
    } else {
      canvas.fill_disc(x, y, 0.5f * size, value, blend);
    }
  }
}

void speckles(Canvas& canvas, Rng& rng, int count, float min_r, float max_r, float contrast) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int i = 0; i < count; ++i) {
    const float x = unit(rng) * static_cast<float>(canvas.size());
    const float y = unit(rng) * static_cast<float>(canvas.size());
    const float r = min_r + (max_r - min_r) * unit(rng) * unit(rng);
    const float base = canvas.at(static_cast<int>(x), static_cast<int>(y));
    const float value = base + (unit(rng) < 0.5f ? -contrast : contrast) * (0.5f + unit(rng));
    canvas.fill_disc(x, y, r, value);
  }
}

// Rows of blocks with joints: bricks, stone blocks, paving slabs, facade panels.
void blocks(Canvas& canvas, Rng& rng, int block_w, int block_h, int joint, float mean, float spread,
            float joint_value, bool staggered, bool random_widths) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::normal_distribution<float> shade(mean, spread);
  const int size = canvas.size();
  block_w = std::max(block_w, 2);  // tiny textures: keep the loops finite
  block_h = std::max(block_h, 1);
  for (int row = 0; row * block_h < size; ++row) {
    int x = staggered && (row % 2 == 1) ? block_w / 2 : 0;
    const int start = x;
    while (x < start + size) {
      int w = block_w;
      if (random_widths)
        w = std::max(block_h, static_cast<int>(static_cast<float>(block_w) * (0.5f + unit(rng))));
      if (x + w > start + size) w = start + size - x;  // close the row so it tiles
      canvas.fill_rect(x, row * block_h, w, block_h, shade(rng));
      canvas.fill_rect(x, row * block_h, joint, block_h, joint_value);
      x += w;
    }
    canvas.fill_rect(0, row * block_h, size, joint, joint_value);
  }
}

}  // namespace

const std::vector<float>& TilingNoise::lattice(int cells) const {
  int log2 = 0;
  while ((1 << log2) < cells) ++log2;
  if (lattices_.size() <= static_cast<std::size_t>(log2)) lattices_.resize(log2 + 1);
  std::vector<float>& table = lattices_[static_cast<std::size_t>(log2)];
  if (table.empty()) {
    const int n = 1 << log2;
    table.resize(static_cast<std::size_t>(n) * n);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const std::uint64_t h =
            mix(seed_ ^ mix(static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ULL +
                            static_cast<std::uint64_t>(y) + (static_cast<std::uint64_t>(n) << 40)));
        table[static_cast<std::size_t>(y) * n + x] =
            static_cast<float>(h >> 40) / static_cast<float>(1ULL << 23) - 1.0f;
      }
  }
  return table;
}

float TilingNoise::value(float x, float y, int cell) const {
  const int cells = std::max(period_ / cell, 1);
  const std::vector<float>& table = lattice(cells);
  const int mask = cells - 1;
  const float gx = x / static_cast<float>(cell);
  const float gy = y / static_cast<float>(cell);
  const float fx = std::floor(gx);
  const float fy = std::floor(gy);
  const int ix = static_cast<int>(fx) & mask;
  const int iy = static_cast<int>(fy) & mask;
  const int ix1 = (ix + 1) & mask;
  const int iy1 = (iy + 1) & mask;
  const float sx = smooth(gx - fx);
  const float sy = smooth(gy - fy);
  const float* row0 = table.data() + static_cast<std::size_t>(iy) * cells;
  const float* row1 = table.data() + static_cast<std::size_t>(iy1) * cells;
  const float top = row0[ix] + sx * (row0[ix1] - row0[ix]);
  const float bottom = row1[ix] + sx * (row1[ix1] - row1[ix]);
  return top + sy * (bottom - top);
}

void TilingNoise::add_octave(std::vector<float>& texels, int size, int cell,
                             float amplitude) const {
  const int cells = std::max(period_ / cell, 1);
  const std::vector<float>& table = lattice(cells);
  const int mask = cells - 1;
  std::vector<float> weight(static_cast<std::size_t>(cell));
  for (int i = 0; i < cell; ++i)
    weight[static_cast<std::size_t>(i)] = smooth(static_cast<float>(i) / static_cast<float>(cell));
  std::vector<float> row(static_cast<std::size_t>(cells));
  for (int y = 0; y < size; ++y) {
    const int iy = (y / cell) & mask;
    const int iy1 = (iy + 1) & mask;
    const float sy = weight[static_cast<std::size_t>(y % cell)];
    const float* row0 = table.data() + static_cast<std::size_t>(iy) * cells;
    const float* row1 = table.data() + static_cast<std::size_t>(iy1) * cells;
    for (int i = 0; i < cells; ++i) row[i] = row0[i] + sy * (row1[i] - row0[i]);
    float* out = texels.data() + static_cast<std::size_t>(y) * size;
    for (int x = 0; x < size; ++x) {
      const int ix = (x / cell) & mask;
      const int ix1 = (ix + 1) & mask;
      const float sx = weight[static_cast<std::size_t>(x % cell)];
      out[x] += amplitude * (row[ix] + sx * (row[ix1] - row[ix]));
    }
  }
}

MipTexture make_procedural_texture(Surface surface, int size, std::uint64_t seed) {
  const std::uint64_t stream =
      derive_seed(seed, 0x7465780000ULL + static_cast<std::uint64_t>(surface));
  Rng rng(stream);
  const TilingNoise noise(size, stream);
  const float s = static_cast<float>(size);
  // Shape counts scale with the texture area so a smaller texture looks the same, coarser.
  const auto per_area = [&](double per_megatexel) {
    return static_cast<int>(per_megatexel * s * s / 1.0e6);
  };
  const int coarse = size / 4;
  switch (surface) {
    case Surface::asphalt: {
      Canvas c(size, 95.0f);
      c.add_noise(noise, 22.0f, coarse, 2);
      dead_leaves(c, rng, per_area(60), s / 40.0f, s / 3.0f, 95.0f, 14.0f, 0.8f, 0.6f);  // repairs
      speckles(c, rng, per_area(26000), 0.6f, 2.6f, 30.0f);                              // stones
      return c.finish();
    }
    case Surface::paving: {
      Canvas c(size, 0.0f);
      blocks(c, rng, size / 8, size / 8, std::max(2, size / 256), 135.0f, 14.0f, 80.0f, false,
             false);
      c.add_noise(noise, 20.0f, coarse, 2);
      speckles(c, rng, per_area(6000), 0.6f, 2.0f, 22.0f);
      dead_leaves(c, rng, per_area(150), s / 60.0f, s / 8.0f, 110.0f, 25.0f, 0.3f, 0.5f);  // stains
      return c.finish();
    }
    case Surface::bricks: {
      Canvas c(size, 0.0f);
      blocks(c, rng, size / 12, size / 36, std::max(2, size / 300), 110.0f, 22.0f, 175.0f, true,
             false);
      c.add_noise(noise, 24.0f, coarse, 2);
      dead_leaves(c, rng, per_area(120), s / 50.0f, s / 5.0f, 120.0f, 35.0f, 0.5f, 0.35f);
      return c.finish();
    }
    case Surface::plaster: {
      Canvas c(size, 160.0f);
      c.add_noise(noise, 30.0f, coarse, 4);
      // Posters, signs, patches and graffiti of every size.
      dead_leaves(c, rng, per_area(700), s / 120.0f, s / 4.0f, 135.0f, 45.0f, 0.75f, 0.9f);
      c.add_noise(TilingNoise(size, stream + 1), 10.0f, 16, 2);
      return c.finish();
    }
    case Surface::stone_blocks: {
      Canvas c(size, 0.0f);
      blocks(c, rng, size / 5, size / 10, std::max(2, size / 200), 150.0f, 25.0f, 90.0f, true,
             true);
      c.add_noise(noise, 26.0f, coarse, 2);
      speckles(c, rng, per_area(3000), 0.8f, 3.0f, 25.0f);
      return c.finish();
    }
    case Surface::panels: {
      Canvas c(size, 0.0f);
      blocks(c, rng, size / 4, size / 6, std::max(2, size / 160), 120.0f, 30.0f, 60.0f, false,
             true);
      dead_leaves(c, rng, per_area(300), s / 80.0f, s / 6.0f, 140.0f, 50.0f, 0.9f, 0.8f);
      c.add_noise(noise, 16.0f, coarse, 2);
      return c.finish();
    }
    case Surface::glass: {
      // Dark panes with blurred reflections of the street opposite.
      Canvas c(size, 55.0f);
      c.add_noise(noise, 35.0f, coarse, 8);
      dead_leaves(c, rng, per_area(200), s / 30.0f, s / 4.0f, 70.0f, 30.0f, 0.8f, 0.5f);
      return c.finish();
    }
    case Surface::door: {
      Canvas c(size, 0.0f);
      blocks(c, rng, size / 4, size / 2, std::max(2, size / 100), 85.0f, 20.0f, 40.0f, false,
             false);
      for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x)  // wood grain: stretched noise
          c.at(x, y) +=
              18.0f * noise.value(static_cast<float>(x) * 8.0f, static_cast<float>(y), 32);
      speckles(c, rng, per_area(800), 1.0f, 3.0f, 40.0f);
      return c.finish();
    }
    case Surface::car_paint: {
      Canvas c(size, 150.0f);
      c.add_noise(noise, 18.0f, coarse, 8);
      dead_leaves(c, rng, per_area(250), s / 60.0f, s / 5.0f, 150.0f, 40.0f, 0.6f, 0.5f);
      speckles(c, rng, per_area(2000), 0.7f, 2.5f, 35.0f);  // dirt
      return c.finish();
    }
    case Surface::car_window: {
      Canvas c(size, 45.0f);
      c.add_noise(noise, 25.0f, coarse, 4);
      dead_leaves(c, rng, per_area(150), s / 30.0f, s / 3.0f, 60.0f, 30.0f, 0.5f, 0.6f);
      return c.finish();
    }
    case Surface::metal: {
      Canvas c(size, 120.0f);
      for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x)
          c.at(x, y) +=
              20.0f * noise.value(static_cast<float>(x) * 6.0f, static_cast<float>(y), 64);
      dead_leaves(c, rng, per_area(400), s / 80.0f, s / 8.0f, 120.0f, 45.0f, 0.9f,
                  0.9f);  // stickers
      return c.finish();
    }
    case Surface::bark: {
      Canvas c(size, 70.0f);
      for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x)
          c.at(x, y) +=
              30.0f * noise.value(static_cast<float>(x) * 4.0f, static_cast<float>(y), 32);
      speckles(c, rng, per_area(5000), 0.8f, 3.0f, 28.0f);
      return c.finish();
    }
    case Surface::foliage: {
      Canvas c(size, 75.0f);
      c.add_noise(noise, 25.0f, coarse, 4);
      dead_leaves(c, rng, per_area(30000), 2.0f, s / 16.0f, 80.0f, 38.0f, 0.05f, 1.0f);
      return c.finish();
    }
    case Surface::count:
      break;
  }
  return Canvas(size, 128.0f).finish();
}

}  // namespace slamtune::synth
