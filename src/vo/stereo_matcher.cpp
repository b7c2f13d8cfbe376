#include "vo/stereo_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace slamtune::vo {

StereoMeasurements match_stereo(
    const std::vector<KeyPoint>& left, const std::vector<Descriptor>& left_descriptors,
    const std::vector<cv::Mat>& left_pyramid, const std::vector<KeyPoint>& right,
    const std::vector<Descriptor>& right_descriptors, const std::vector<cv::Mat>& right_pyramid,
    const std::vector<double>& scales, const StereoCamera& camera, const StereoOptions& options) {
  StereoMeasurements out;
  out.right_u.assign(left.size(), -1.0f);
  out.depth.assign(left.size(), -1.0f);
  const int rows = left_pyramid.empty() ? 0 : left_pyramid[0].rows;
  // Right keypoints indexed by every row their band covers.
  std::vector<std::vector<int>> by_row(static_cast<std::size_t>(rows));
  for (std::size_t j = 0; j < right.size(); ++j) {
    const double r = options.row_tolerance * scales[static_cast<std::size_t>(right[j].octave)];
    const int lo = std::max(0, static_cast<int>(std::floor(right[j].y - r)));
    const int hi = std::min(rows - 1, static_cast<int>(std::ceil(right[j].y + r)));
    for (int y = lo; y <= hi; ++y)
      by_row[static_cast<std::size_t>(y)].push_back(static_cast<int>(j));
  }
  const double max_disparity = camera.bf() / options.min_depth;
  const int w = options.sad_window;
  const int search = options.sad_search;
  std::vector<float> sad(static_cast<std::size_t>(2 * search + 1));
  std::vector<std::pair<int, std::size_t>> scored;  // (SAD, left index)

  for (std::size_t i = 0; i < left.size(); ++i) {
    const KeyPoint& kl = left[i];
    const int row = static_cast<int>(std::lround(kl.y));
    if (row < 0 || row >= rows) continue;
    const double min_u = kl.x - max_disparity, max_u = kl.x - options.min_disparity;
    int best = std::numeric_limits<int>::max();
    int best_j = -1;
    for (const int j : by_row[static_cast<std::size_t>(row)]) {
      const KeyPoint& kr = right[static_cast<std::size_t>(j)];
      if (kr.octave < kl.octave - 1 || kr.octave > kl.octave + 1) continue;
      if (kr.x < min_u || kr.x > max_u) continue;
      const int d =
          descriptor_distance(left_descriptors[i], right_descriptors[static_cast<std::size_t>(j)]);
      if (d < best) {
        best = d;
        best_j = j;
      }
    }
    if (best_j < 0 || best > options.th_orb) continue;

    // SAD refinement at the left keypoint's level, patches normalised by their centre intensity.
    const auto level = static_cast<std::size_t>(kl.octave);
    if (level >= left_pyramid.size() || level >= right_pyramid.size()) continue;
    const cv::Mat& il = left_pyramid[level];
    const cv::Mat& ir = right_pyramid[level];
    const double inv_scale = 1.0 / scales[level];
    // Level-0 <-> level coordinates with pixel centres aligned (as cv::resize builds the pyramid).
    const auto to_level = [&](double x) {
      return static_cast<int>(std::lround((x + 0.5) * inv_scale - 0.5));
    };
    const int ul = to_level(kl.x);
    const int vl = to_level(kl.y);
    const int ur0 = static_cast<int>(to_level(right[static_cast<std::size_t>(best_j)].x));
    if (vl - w < 0 || vl + w >= il.rows || ul - w < 0 || ul + w >= il.cols) continue;
    if (ur0 - search - w < 0 || ur0 + search + w >= ir.cols) continue;
    const int center_l = il.at<std::uint8_t>(vl, ul);
    int best_sad = std::numeric_limits<int>::max();
    int best_inc = 0;
    for (int inc = -search; inc <= search; ++inc) {
      const int center_r = ir.at<std::uint8_t>(vl, ur0 + inc);
      int total = 0;
      for (int dy = -w; dy <= w; ++dy) {
        const std::uint8_t* pl = il.ptr<std::uint8_t>(vl + dy) + ul - w;
        const std::uint8_t* pr = ir.ptr<std::uint8_t>(vl + dy) + ur0 + inc - w;
        for (int dx = 0; dx <= 2 * w; ++dx)
          total += std::abs((pl[dx] - center_l) - (pr[dx] - center_r));
      }
      sad[static_cast<std::size_t>(inc + search)] = static_cast<float>(total);
      if (total < best_sad) {
        best_sad = total;
        best_inc = inc;
      }
    }
    if (best_inc == -search || best_inc == search) continue;  // minimum on the border: unreliable
    const float d1 = sad[static_cast<std::size_t>(best_inc + search - 1)];
    const float d2 = sad[static_cast<std::size_t>(best_inc + search)];
    const float d3 = sad[static_cast<std::size_t>(best_inc + search + 1)];
    const float curvature = 2.0f * (d1 + d3 - 2.0f * d2);
    if (curvature <= 0.0f) continue;
    const float delta = (d1 - d3) / curvature;
    if (delta < -1.0f || delta > 1.0f) continue;
    const double ur = scales[level] * (ur0 + best_inc + static_cast<double>(delta) + 0.5) - 0.5;
    const double disparity = kl.x - ur;
    if (disparity < options.min_disparity || disparity > max_disparity) continue;
    out.right_u[i] = static_cast<float>(ur);
    out.depth[i] = static_cast<float>(camera.bf() / disparity);
    scored.emplace_back(best_sad, i);
  }
  if (!scored.empty()) {
    std::vector<int> values;
    values.reserve(scored.size());
    for (const auto& s : scored) values.push_back(s.first);
    std::nth_element(values.begin(),
                     values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
    const double limit = options.sad_outlier_factor * values[values.size() / 2];
    for (const auto& [score, i] : scored) {
      if (score > limit) {
        out.right_u[i] = -1.0f;
        out.depth[i] = -1.0f;
      } else {
        ++out.matched;
      }
    }
  }
  return out;
}

}  // namespace slamtune::vo
