#pragma once
// Images with known content for the stage tests: smooth random texture, and a rectified stereo
// pair of a textured fronto-parallel plane at a known depth.

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace slamtune::vo::test_images {

// Blob texture: noise blurred at two scales, stretched to the full 8-bit range.
inline cv::Mat random_texture(int width, int height, unsigned seed) {
  cv::RNG rng(seed);
  cv::Mat coarse(height / 4 + 1, width / 4 + 1, CV_32F), fine(height, width, CV_32F);
  rng.fill(coarse, cv::RNG::UNIFORM, 0.0, 1.0);
  rng.fill(fine, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::Mat up;
  cv::resize(coarse, up, cv::Size(width, height), 0, 0, cv::INTER_CUBIC);
  cv::GaussianBlur(fine, fine, cv::Size(0, 0), 1.2);
  cv::Mat mix = up + 0.6 * fine;
  cv::normalize(mix, mix, 0, 255, cv::NORM_MINMAX);
  cv::Mat out;
  mix.convertTo(out, CV_8U);
  return out;
}

// Right image of a plane at constant disparity d: right(x) = left(x + d) (sub-pixel, bilinear).
inline cv::Mat shifted_right(const cv::Mat& left, double disparity) {
  const cv::Matx23d shift(1, 0, disparity, 0, 1, 0);
  cv::Mat right;
  cv::warpAffine(left, right, shift, left.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REFLECT);
  // WARP_INVERSE_MAP: dst(x) = src(M x) = src(x + d).
  return right;
}

}  // namespace slamtune::vo::test_images
