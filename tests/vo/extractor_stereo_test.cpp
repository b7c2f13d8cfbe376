#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "test_images.hpp"
#include "vo/orb_extractor.hpp"
#include "vo/stereo_matcher.hpp"

using namespace slamtune::vo;

TEST(OrbExtractor, FeaturesPerLevelFollowTheGeometricSeries) {
  const auto counts = features_per_level(2000, 1.2, 8);
  ASSERT_EQ(counts.size(), 8u);
  EXPECT_EQ(std::accumulate(counts.begin(), counts.end(), 0), 2000);
  for (std::size_t i = 1; i + 1 < counts.size(); ++i) EXPECT_LT(counts[i], counts[i - 1]);
  EXPECT_NEAR(static_cast<double>(counts[0]) / counts[1], 1.2, 0.02);
}

TEST(OrbExtractor, ExtractsTheRequestedNumberSpreadOverTheImage) {
  const cv::Mat image = test_images::random_texture(640, 192, 3);
  OrbOptions o;
  o.n_features = 1000;
  const auto f = OrbExtractor(o).extract(image);
  EXPECT_GT(f.keypoints.size(), 800u);
  EXPECT_LE(f.keypoints.size(), 1000u);
  EXPECT_EQ(f.keypoints.size(), f.descriptors.size());
  // Spread: every quarter of the image holds a fair share of the keypoints.
  int quadrant[4] = {0, 0, 0, 0};
  for (const auto& k : f.keypoints) {
    EXPECT_GE(k.x, static_cast<float>(o.edge_threshold - 1));
    EXPECT_LT(k.x, static_cast<float>(image.cols - o.edge_threshold + 1));
    ++quadrant[(k.x > 0.5f * static_cast<float>(image.cols) ? 1 : 0) +
               (k.y > 0.5f * static_cast<float>(image.rows) ? 2 : 0)];
  }
  for (int q : quadrant) EXPECT_GT(q, static_cast<int>(f.keypoints.size()) / 8);
}

// A cell whose only corners are weaker than iniThFAST still gets keypoints through minThFAST;
// with minThFAST = iniThFAST it stays empty.
TEST(OrbExtractor, FallsBackToMinThFastInCellsWithoutStrongCorners) {
  // Flat grey, with low-contrast texture (range 20 grey levels: no FAST score can reach 20) in the
  // top-left 64x64 and high-contrast texture (range 160) in the bottom-right 64x64.
  cv::Mat image(128, 128, CV_8UC1, cv::Scalar(100));
  const cv::Mat texture = test_images::random_texture(64, 64, 21);
  cv::Mat weak, strong;
  texture.convertTo(weak, CV_8U, 20.0 / 255.0, 90.0);
  texture.convertTo(strong, CV_8U, 160.0 / 255.0, 20.0);
  weak.copyTo(image(cv::Rect(0, 0, 64, 64)));
  strong.copyTo(image(cv::Rect(64, 64, 64, 64)));
  OrbOptions o;
  o.n_levels = 1;
  o.cell_size = 32;
  o.ini_th_fast = 20;
  o.min_th_fast = 7;
  const auto count_in = [](const std::vector<KeyPoint>& kps, int x0, int x1) {
    const auto lo = static_cast<float>(x0), hi = static_cast<float>(x1);
    return std::count_if(kps.begin(), kps.end(), [&](const KeyPoint& k) {
      return k.x >= lo && k.x < hi && k.y >= lo && k.y < hi;
    });
  };
  const auto with_fallback = OrbExtractor(o).detect_level(image, 0, 500);
  EXPECT_GT(count_in(with_fallback, 19, 64), 0) << "weak cell should fall back to minThFAST";
  EXPECT_GT(count_in(with_fallback, 64, 110), 0);
  for (const auto& k : with_fallback) {
    if (k.x < 64 && k.y < 64) {
      EXPECT_LT(k.response, 20.0f);
    }
  }
  o.min_th_fast = 20;
  const auto without = OrbExtractor(o).detect_level(image, 0, 500);
  EXPECT_EQ(count_in(without, 19, 64), 0);
  EXPECT_GT(count_in(without, 64, 110), 0);
}

TEST(OrbExtractor, DescriptorsAreRotationInvariant) {
  const cv::Mat image = test_images::random_texture(300, 300, 11);
  OrbOptions o;
  o.n_features = 300;
  o.n_levels = 1;
  OrbExtractor extractor(o);
  const auto a = extractor.extract(image);
  cv::Mat rotated;
  const cv::Point2f center(149.5f, 149.5f);
  cv::warpAffine(image, rotated, cv::getRotationMatrix2D(center, 30.0, 1.0), image.size());
  const auto b = extractor.extract(rotated);
  // For keypoints found in both images (same location after rotation), descriptors agree closely.
  const double c = std::cos(-30.0 * CV_PI / 180), s = std::sin(-30.0 * CV_PI / 180);
  int pairs = 0, close = 0;
  for (std::size_t i = 0; i < a.keypoints.size(); ++i) {
    const double dx = a.keypoints[i].x - center.x, dy = a.keypoints[i].y - center.y;
    const double rx = c * dx - s * dy + center.x, ry = s * dx + c * dy + center.y;
    for (std::size_t j = 0; j < b.keypoints.size(); ++j)
      if (std::hypot(b.keypoints[j].x - rx, b.keypoints[j].y - ry) < 1.0) {
        ++pairs;
        if (descriptor_distance(a.descriptors[i], b.descriptors[j]) < 64) ++close;
        break;
      }
  }
  ASSERT_GT(pairs, 20);
  EXPECT_GT(static_cast<double>(close) / pairs, 0.7);
}

// Stereo depth on a rendered pair: a textured plane at 12 m seen by a KITTI-like rig.
TEST(StereoMatcher, RecoversTheDepthOfARenderedPlane) {
  const StereoCamera camera{700.0, 700.0, 320.0, 96.0, 0.54, 640, 192};
  const double depth = 12.0;
  const double disparity = camera.bf() / depth;  // 31.5 px, sub-pixel on purpose
  const cv::Mat left = test_images::random_texture(640, 192, 5);
  const cv::Mat right = test_images::shifted_right(left, disparity);
  OrbOptions o;
  o.n_features = 1000;
  const OrbExtractor extractor(o);
  const auto lf = extractor.extract(left);
  const auto rf = extractor.extract(right);
  const auto m =
      match_stereo(lf.keypoints, lf.descriptors, lf.pyramid, rf.keypoints, rf.descriptors,
                   rf.pyramid, extractor.scales(), camera, StereoOptions{});
  EXPECT_GT(m.matched, static_cast<int>(lf.keypoints.size()) / 2);
  std::vector<double> errors;
  for (std::size_t i = 0; i < lf.keypoints.size(); ++i)
    if (m.depth[i] > 0) {
      errors.push_back(std::abs(m.depth[i] - depth));
      EXPECT_NEAR(lf.keypoints[i].x - m.right_u[i], camera.bf() / m.depth[i], 1e-3);
    }
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 0.01 * depth);       // median within 1 %
  EXPECT_LT(errors[errors.size() * 9 / 10], 0.05 * depth);  // 90 % within 5 %
}

TEST(StereoMatcher, RespectsTheDisparityRange) {
  const StereoCamera camera{700.0, 700.0, 320.0, 96.0, 0.54, 640, 192};
  const cv::Mat left = test_images::random_texture(640, 192, 9);
  const cv::Mat right = test_images::shifted_right(left, 40.0);  // depth 9.45 m
  const OrbExtractor extractor(OrbOptions{});
  const auto lf = extractor.extract(left);
  const auto rf = extractor.extract(right);
  StereoOptions far_only;
  far_only.min_depth = 20.0;  // disparity at most 18.9 px: the true 40 px is outside
  const auto m = match_stereo(lf.keypoints, lf.descriptors, lf.pyramid, rf.keypoints,
                              rf.descriptors, rf.pyramid, extractor.scales(), camera, far_only);
  for (std::size_t i = 0; i < lf.keypoints.size(); ++i) {
    if (m.depth[i] > 0) {
      EXPECT_GE(m.depth[i], 20.0 - 1e-3);
    }
  }
  EXPECT_LT(m.matched, static_cast<int>(lf.keypoints.size()) / 10);
}
