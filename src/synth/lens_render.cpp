#include "synth/lens_render.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/input_error.hpp"

namespace slamtune::synth {
namespace {

constexpr double kSupersample = 2.0;  // wide-image pixels per output pixel at the centre
constexpr int kMargin = 3;            // wide-image pixels beyond the outermost ray
constexpr float kOffsets[4][2] = {
    {-0.25f, -0.25f}, {0.25f, -0.25f}, {-0.25f, 0.25f}, {0.25f, 0.25f}};

}  // namespace

LensResampler::LensResampler(const dataset::CameraLens& lens, int width, int height)
    : width_(width), height_(height) {
  std::vector<Eigen::Vector2d> rays(static_cast<std::size_t>(width) * height * 4);
  double x_min = std::numeric_limits<double>::max(), x_max = -x_min;
  double y_min = x_min, y_max = -x_min;
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u)
      for (int k = 0; k < 4; ++k) {
        const auto ray = lens.unproject({u + double{kOffsets[k][0]}, v + double{kOffsets[k][1]}});
        if (!ray)
          throw InputError("--camera-model", 0,
                           "the lens sees 90 degrees or more off its axis inside the image: "
                           "choose a longer focal length");
        rays[(static_cast<std::size_t>(v) * width + u) * 4 + k] = *ray;
        x_min = std::min(x_min, ray->x());
        x_max = std::max(x_max, ray->x());
        y_min = std::min(y_min, ray->y());
        y_max = std::max(y_max, ray->y());
      }
  pinhole_.fx = kSupersample * lens.fx;
  pinhole_.fy = kSupersample * lens.fy;
  pinhole_.cx = kMargin - pinhole_.fx * x_min;
  pinhole_.cy = kMargin - pinhole_.fy * y_min;
  pinhole_.width = static_cast<int>(std::ceil(pinhole_.fx * (x_max - x_min))) + 2 * kMargin + 1;
  pinhole_.height = static_cast<int>(std::ceil(pinhole_.fy * (y_max - y_min))) + 2 * kMargin + 1;
  samples_.resize(rays.size() * 2);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    samples_[2 * i] = static_cast<float>(pinhole_.fx * rays[i].x() + pinhole_.cx);
    samples_[2 * i + 1] = static_cast<float>(pinhole_.fy * rays[i].y() + pinhole_.cy);
  }
}

void LensResampler::resample(const std::vector<float>& wide, std::vector<float>& out) const {
  const int w = pinhole_.width;
  out.resize(static_cast<std::size_t>(width_) * height_);
  for (std::size_t pixel = 0; pixel < out.size(); ++pixel) {
    float sum = 0.0f;
    for (int k = 0; k < 4; ++k) {
      const float x = samples_[(pixel * 4 + k) * 2], y = samples_[(pixel * 4 + k) * 2 + 1];
      // Inside by construction (kMargin): every sample has its four neighbours.
      const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
      const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
      const float* row = wide.data() + static_cast<std::size_t>(y0) * w + x0;
      const float top = row[0] + fx * (row[1] - row[0]);
      const float bottom = row[w] + fx * (row[w + 1] - row[w]);
      sum += top + fy * (bottom - top);
    }
    out[pixel] = 0.25f * sum;
  }
}

}  // namespace slamtune::synth
