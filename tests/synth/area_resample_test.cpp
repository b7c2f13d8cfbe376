// Shrinking photographs for textures: means preserved, exact box averages for integer factors.
#include "synth/area_resample.hpp"

#include <gtest/gtest.h>

#include <numeric>

namespace slamtune::synth {
namespace {

TEST(AreaResample, IntegerFactorIsTheBoxAverage) {
  const int w = 8, h = 6;
  std::vector<std::uint8_t> pixels(w * h);
  for (int i = 0; i < w * h; ++i) pixels[i] = static_cast<std::uint8_t>(i * 5 % 251);
  const auto out = area_downsample(pixels, w, h, 4, 3);
  ASSERT_EQ(out.size(), 12u);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) {
      const auto at = [&](int xx, int yy) { return static_cast<float>(pixels[yy * w + xx]); };
      const float box = (at(2 * x, 2 * y) + at(2 * x + 1, 2 * y) + at(2 * x, 2 * y + 1) +
                         at(2 * x + 1, 2 * y + 1)) /
                        4.0f;
      EXPECT_NEAR(out[y * 4 + x], box, 1e-4f) << x << "," << y;
    }
}

TEST(AreaResample, FractionalFactorKeepsTheMeanAndConstants) {
  const int w = 37, h = 23;
  std::vector<std::uint8_t> pixels(w * h);
  for (int i = 0; i < w * h; ++i) pixels[i] = static_cast<std::uint8_t>((i * 37 + i / w) % 256);
  const auto out = area_downsample(pixels, w, h, 16, 16);
  const double mean_in = std::accumulate(pixels.begin(), pixels.end(), 0.0) / (w * h);
  const double mean_out =
      std::accumulate(out.begin(), out.end(), 0.0) / static_cast<double>(out.size());
  EXPECT_NEAR(mean_out, mean_in, 1e-3);
  for (float v : out) {
    EXPECT_GE(v, 0.0f);
    EXPECT_LE(v, 255.0f + 1e-3f);
  }
  const std::vector<std::uint8_t> flat(w * h, 77);
  for (float v : area_downsample(flat, w, h, 16, 8)) EXPECT_NEAR(v, 77.0f, 1e-3f);
  // Same size: the identity.
  const auto same = area_downsample(pixels, w, h, w, h);
  for (int i = 0; i < w * h; ++i) EXPECT_NEAR(same[i], pixels[i], 1e-4f);
}

}  // namespace
}  // namespace slamtune::synth
