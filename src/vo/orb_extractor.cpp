#include "vo/orb_extractor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

namespace slamtune::vo {
namespace {

constexpr int kHalfPatch = 15;      // orientation disc radius (31-pixel patch)
constexpr int kPatternRadius = 13;  // BRIEF samples stay inside the disc under any rotation

// 256 point pairs drawn once from an isotropic Gaussian (sigma = patch/5, Calonder et al.'s
// best-performing BRIEF sampling), clipped to the disc. A fixed engine and our own Box-Muller
// make the pattern identical on every platform.
std::vector<std::array<signed char, 4>> make_pattern() {
  std::mt19937 engine(0x5eed0b1fu);
  const auto uniform = [&]() { return (static_cast<double>(engine()) + 0.5) / 4294967296.0; };
  const auto gaussian = [&]() {
    return std::sqrt(-2.0 * std::log(uniform())) * std::cos(2.0 * M_PI * uniform());
  };
  const double sigma = 31.0 / 5.0;
  std::vector<std::array<signed char, 4>> pattern;
  while (pattern.size() < 256) {
    std::array<int, 4> p{};
    for (auto& c : p) c = static_cast<int>(std::lround(gaussian() * sigma));
    const auto inside = [](int x, int y) {
      return x * x + y * y <= kPatternRadius * kPatternRadius;
    };
    if (!inside(p[0], p[1]) || !inside(p[2], p[3]) || (p[0] == p[2] && p[1] == p[3])) continue;
    pattern.push_back({static_cast<signed char>(p[0]), static_cast<signed char>(p[1]),
                       static_cast<signed char>(p[2]), static_cast<signed char>(p[3])});
  }
  return pattern;
}

}  // namespace

std::vector<int> features_per_level(int n_features, double scale_factor, int n_levels) {
  std::vector<int> counts(static_cast<std::size_t>(n_levels));
  const double factor = 1.0 / scale_factor;
  double desired = n_features * (1 - factor) / (1 - std::pow(factor, n_levels));
  if (n_levels == 1) desired = n_features;
  int sum = 0;
  for (int level = 0; level < n_levels - 1; ++level) {
    counts[static_cast<std::size_t>(level)] = static_cast<int>(std::lround(desired));
    sum += counts[static_cast<std::size_t>(level)];
    desired *= factor;
  }
  counts.back() = std::max(n_features - sum, 0);
  return counts;
}

OrbExtractor::OrbExtractor(const OrbOptions& options) : options_(options) {
  scales_.resize(static_cast<std::size_t>(options.n_levels));
  for (int level = 0; level < options.n_levels; ++level)
    scales_[static_cast<std::size_t>(level)] = std::pow(options.scale_factor, level);
  features_per_level_ =
      features_per_level(options.n_features, options.scale_factor, options.n_levels);
  circle_extent_.resize(kHalfPatch + 1);
  for (int v = 0; v <= kHalfPatch; ++v)
    circle_extent_[static_cast<std::size_t>(v)] =
        static_cast<int>(std::floor(std::sqrt(kHalfPatch * kHalfPatch - v * v + 0.5)));
  pattern_ = make_pattern();
  rotated_.resize(kAngleBins);
  for (int bin = 0; bin < kAngleBins; ++bin) {
    const double a = 2.0 * M_PI * bin / kAngleBins;
    const double c = std::cos(a), s = std::sin(a);
    for (std::size_t k = 0; k < 256; ++k) {
      const auto& p = pattern_[k];
      auto& r = rotated_[static_cast<std::size_t>(bin)][k];
      for (int j = 0; j < 2; ++j) {
        const double x = p[static_cast<std::size_t>(2 * j)],
                     y = p[static_cast<std::size_t>(2 * j + 1)];
        r[static_cast<std::size_t>(2 * j)] = static_cast<signed char>(std::lround(x * c - y * s));
        r[static_cast<std::size_t>(2 * j + 1)] =
            static_cast<signed char>(std::lround(x * s + y * c));
      }
    }
  }
}

std::vector<cv::Mat> OrbExtractor::build_pyramid(const cv::Mat& image) const {
  std::vector<cv::Mat> pyramid(static_cast<std::size_t>(options_.n_levels));
  pyramid[0] = image;
  for (int level = 1; level < options_.n_levels; ++level) {
    const double s = scales_[static_cast<std::size_t>(level)];
    const cv::Size size(static_cast<int>(std::lround(image.cols / s)),
                        static_cast<int>(std::lround(image.rows / s)));
    if (size.width < 2 * options_.edge_threshold + 2 ||
        size.height < 2 * options_.edge_threshold + 2) {
      pyramid.resize(static_cast<std::size_t>(level));  // too small to hold a patch
      break;
    }
    cv::resize(pyramid[static_cast<std::size_t>(level - 1)],
               pyramid[static_cast<std::size_t>(level)], size, 0, 0, cv::INTER_LINEAR);
  }
  return pyramid;
}

std::vector<KeyPoint> OrbExtractor::detect_level(const cv::Mat& image, int level,
                                                 int wanted) const {
  std::vector<KeyPoint> result;
  result.reserve(static_cast<std::size_t>(std::max(wanted, 0)));
  const int border = options_.edge_threshold - 3;  // FAST needs a 3-pixel ring inside the edge
  const cv::Rect roi(border, border, image.cols - 2 * border, image.rows - 2 * border);
  if (roi.width <= 6 || roi.height <= 6 || wanted <= 0) return result;
  const int cell = options_.cell_size;
  const int inner_w = image.cols - 2 * options_.edge_threshold;
  const int inner_h = image.rows - 2 * options_.edge_threshold;
  const int cols = std::max(1, (inner_w + cell - 1) / cell);
  const int rows = std::max(1, (inner_h + cell - 1) / cell);
  // Corners of all cells in one flat list (cell index beside each), sorted by cell and then by
  // strength: one allocation per level instead of one growing vector per cell.
  struct Candidate {
    int cell;
    KeyPoint kp;
  };
  std::vector<Candidate> found;
  std::vector<int> per_cell(static_cast<std::size_t>(cols * rows), 0);
  const auto bucket = [&](const std::vector<cv::KeyPoint>& corners, int ox, int oy, int only_cell) {
    for (const auto& c : corners) {
      const float x = c.pt.x + static_cast<float>(ox);
      const float y = c.pt.y + static_cast<float>(oy);
      const float ix = x - static_cast<float>(options_.edge_threshold);
      const float iy = y - static_cast<float>(options_.edge_threshold);
      if (ix < 0 || iy < 0 || ix >= static_cast<float>(inner_w) ||
          iy >= static_cast<float>(inner_h))
        continue;
      const int index = static_cast<int>(iy) / cell * cols + static_cast<int>(ix) / cell;
      if (only_cell >= 0 && index != only_cell) continue;
      found.push_back({index, {x, y, 0.0f, c.response, level}});
      ++per_cell[static_cast<std::size_t>(index)];
    }
  };
  // iniThFAST over the whole level first; then minThFAST only in the cells left empty.
  std::vector<cv::KeyPoint> corners;
  cv::FAST(image(roi), corners, options_.ini_th_fast, true);
  found.reserve(corners.size() + corners.size() / 4);
  bucket(corners, border, border, -1);
  if (options_.min_th_fast < options_.ini_th_fast) {
    for (int cy = 0; cy < rows; ++cy)
      for (int cx = 0; cx < cols; ++cx) {
        const int index = cy * cols + cx;
        if (per_cell[static_cast<std::size_t>(index)] > 0) continue;
        // The cell plus the 3-pixel ring FAST needs, clipped to the level.
        const int x0 = options_.edge_threshold + cx * cell - 3;
        const int y0 = options_.edge_threshold + cy * cell - 3;
        const int x1 = std::min(options_.edge_threshold + (cx + 1) * cell + 3, image.cols - border);
        const int y1 = std::min(options_.edge_threshold + (cy + 1) * cell + 3, image.rows - border);
        if (x1 - x0 < 7 || y1 - y0 < 7) continue;
        corners.clear();
        cv::FAST(image(cv::Rect(x0, y0, x1 - x0, y1 - y0)), corners, options_.min_th_fast, true);
        bucket(corners, x0, y0, index);
      }
  }
  std::sort(found.begin(), found.end(), [](const Candidate& a, const Candidate& b) {
    if (a.cell != b.cell) return a.cell < b.cell;
    const KeyPoint &p = a.kp, &q = b.kp;
    return p.response > q.response ||
           (p.response == q.response && (p.y < q.y || (p.y == q.y && p.x < q.x)));
  });
  std::vector<std::size_t> first(per_cell.size() + 1, 0);  // start of each cell's run
  for (std::size_t c = 0; c < per_cell.size(); ++c)
    first[c + 1] = first[c] + static_cast<std::size_t>(per_cell[c]);
  // Round-robin over cells by rank: every cell gives its best corner before any gives its second.
  std::vector<KeyPoint> round;
  for (std::size_t rank = 0; static_cast<int>(result.size()) < wanted; ++rank) {
    round.clear();
    for (std::size_t c = 0; c < per_cell.size(); ++c)
      if (rank < static_cast<std::size_t>(per_cell[c])) round.push_back(found[first[c] + rank].kp);
    if (round.empty()) break;
    const auto room = static_cast<std::size_t>(wanted) - result.size();
    if (round.size() > room) {
      std::stable_sort(round.begin(), round.end(), [](const KeyPoint& a, const KeyPoint& b) {
        return a.response > b.response;
      });
      round.resize(room);
    }
    result.insert(result.end(), round.begin(), round.end());
  }
  return result;
}

ExtractedFeatures OrbExtractor::extract(const cv::Mat& image) const {
  ExtractedFeatures out;
  out.pyramid = build_pyramid(image);
  out.keypoints.reserve(static_cast<std::size_t>(options_.n_features));
  out.descriptors.reserve(static_cast<std::size_t>(options_.n_features));
  cv::Mat blurred;
  for (std::size_t level = 0; level < out.pyramid.size(); ++level) {
    const cv::Mat& img = out.pyramid[level];
    auto keypoints = detect_level(img, static_cast<int>(level), features_per_level_[level]);
    if (keypoints.empty()) continue;
    cv::GaussianBlur(img, blurred, cv::Size(7, 7), options_.blur_sigma, options_.blur_sigma,
                     cv::BORDER_REFLECT_101);
    const auto step = static_cast<int>(img.step);
    for (auto& kp : keypoints) {
      const int cx = static_cast<int>(std::lround(kp.x));
      const int cy = static_cast<int>(std::lround(kp.y));
      // Orientation: angle of the intensity centroid of the disc.
      const std::uint8_t* center = img.ptr<std::uint8_t>(cy) + cx;
      int m01 = 0, m10 = 0;
      for (int u = -kHalfPatch; u <= kHalfPatch; ++u) m10 += u * center[u];
      for (int v = 1; v <= kHalfPatch; ++v) {
        int v_sum = 0;
        const int d = circle_extent_[static_cast<std::size_t>(v)];
        for (int u = -d; u <= d; ++u) {
          const int below = center[u + v * step], above = center[u - v * step];
          v_sum += below - above;
          m10 += u * (below + above);
        }
        m01 += v * v_sum;
      }
      kp.angle = static_cast<float>(std::atan2(static_cast<double>(m01), static_cast<double>(m10)));

      double turns = kp.angle / (2.0 * M_PI);
      turns -= std::floor(turns);
      const auto bin =
          static_cast<std::size_t>(static_cast<int>(std::lround(turns * kAngleBins)) % kAngleBins);
      const auto& pattern = rotated_[bin];
      const std::uint8_t* bcenter = blurred.ptr<std::uint8_t>(cy) + cx;
      const auto bstep = static_cast<int>(blurred.step);
      // Branch-free: the comparison result is shifted into place (a branch per bit mispredicts
      // half the time on texture).
      Descriptor d{};
      for (std::size_t word = 0; word < 4; ++word) {
        std::uint64_t bits = 0;
        for (std::size_t b = 0; b < 64; ++b) {
          const auto& p = pattern[word * 64 + b];
          bits |= static_cast<std::uint64_t>(bcenter[p[1] * bstep + p[0]] <
                                             bcenter[p[3] * bstep + p[2]])
                  << b;
        }
        d[word] = bits;
      }
      const auto scale = static_cast<float>(scales_[level]);
      // cv::resize aligns pixel centres, not corners: level pixel x covers level-0 pixels around
      // (x + 0.5) * scale - 0.5. Plain x * scale would bias coarse-level keypoints by up to a
      // pixel towards the origin, which acts like a wrong principal point for them.
      kp.x = (kp.x + 0.5f) * scale - 0.5f;
      kp.y = (kp.y + 0.5f) * scale - 0.5f;
      out.keypoints.push_back(kp);
      out.descriptors.push_back(d);
    }
  }
  return out;
}

}  // namespace slamtune::vo
