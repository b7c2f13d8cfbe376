#include "synth/area_resample.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>

namespace slamtune::synth {
namespace {

// The input pixels an output pixel covers along one axis, with their weights (summing to 1).
struct Footprint {
  int first = 0;
  std::vector<float> weights;
};

std::vector<Footprint> footprints(int size, int out_size) {
  const double scale = static_cast<double>(size) / out_size;
  std::vector<Footprint> result(static_cast<std::size_t>(out_size));
  for (int o = 0; o < out_size; ++o) {
    const double begin = o * scale, end = std::min<double>((o + 1) * scale, size);
    Footprint& f = result[static_cast<std::size_t>(o)];
    f.first = static_cast<int>(std::floor(begin));
    for (int i = f.first; i < size && i < end; ++i) {
      const double covered = std::min<double>(i + 1, end) - std::max<double>(i, begin);
      f.weights.push_back(static_cast<float>(covered / scale));
    }
  }
  return result;
}

}  // namespace

std::vector<float> area_downsample(const std::vector<std::uint8_t>& pixels, int width, int height,
                                   int out_width, int out_height) {
  assert(out_width > 0 && out_width <= width && out_height > 0 && out_height <= height);
  assert(pixels.size() == static_cast<std::size_t>(width) * height);
  const auto columns = footprints(width, out_width);
  const auto rows = footprints(height, out_height);
  // Horizontal pass per input row, then the vertical pass over those rows.
  std::vector<float> narrow(static_cast<std::size_t>(out_width) * height);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* in = pixels.data() + static_cast<std::size_t>(y) * width;
    float* out = narrow.data() + static_cast<std::size_t>(y) * out_width;
    for (int x = 0; x < out_width; ++x) {
      const Footprint& f = columns[static_cast<std::size_t>(x)];
      float sum = 0.0f;
      for (std::size_t k = 0; k < f.weights.size(); ++k)
        sum += f.weights[k] * static_cast<float>(in[f.first + static_cast<int>(k)]);
      out[x] = sum;
    }
  }
  std::vector<float> result(static_cast<std::size_t>(out_width) * out_height, 0.0f);
  for (int y = 0; y < out_height; ++y) {
    const Footprint& f = rows[static_cast<std::size_t>(y)];
    float* out = result.data() + static_cast<std::size_t>(y) * out_width;
    for (std::size_t k = 0; k < f.weights.size(); ++k) {
      const float* in =
          narrow.data() + static_cast<std::size_t>(f.first + static_cast<int>(k)) * out_width;
      for (int x = 0; x < out_width; ++x) out[x] += f.weights[k] * in[x];
    }
  }
  return result;
}

}  // namespace slamtune::synth
