// Times the stages of stvo's feature extraction on one stereo pair (CPU time, one thread):
//   stvo_extract [LEFT.png RIGHT.png] [repeats]
// Default pair: frame 0 of ../shared/data/kitti-raw-2011_09_26_drive_0001. For comparison it
// also times OpenCV's cv::ORB with the same feature count.
#include <cstdio>
#include <filesystem>
#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "dataset/stereo_images.hpp"
#include "vo/orb_extractor.hpp"
#include "vo/run_stats.hpp"
#include "vo/settings.hpp"
#include "vo/stereo_matcher.hpp"

using namespace slamtune::vo;

int main(int argc, char** argv) {
  cv::setNumThreads(0);
  const std::filesystem::path drive =
      std::filesystem::path(SLAMTUNE_SHARED_DIR) / "data" / "kitti-raw-2011_09_26_drive_0001";
  const std::string left_file =
      argc > 2 ? argv[1] : (drive / "image_00/data/0000000000.png").string();
  const std::string right_file =
      argc > 2 ? argv[2] : (drive / "image_01/data/0000000000.png").string();
  const int repeats = argc > 3 ? std::stoi(argv[3]) : 20;
  cv::Mat left, right;
  try {  // stvo's own image reader (libpng/libjpeg)
    left = slamtune::dataset::load_gray_image(left_file);
    right = slamtune::dataset::load_gray_image(right_file);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stvo_extract: %s\n", e.what());
    return 2;
  }
  const Settings s;
  OrbOptions o;
  const OrbExtractor extractor(o);
  const auto time = [&](const char* name, auto&& f) {
    f();
    const double start = thread_cpu_seconds();
    for (int r = 0; r < repeats; ++r) f();
    std::printf("%-34s %8.2f ms\n", name, 1000.0 * (thread_cpu_seconds() - start) / repeats);
  };
  std::printf("image %dx%d, %d repeats, CPU time per call\n", left.cols, left.rows, repeats);
  std::vector<cv::KeyPoint> kps;
  time("cv::FAST level 0, th=iniThFAST", [&] { cv::FAST(left, kps, s.ini_th_fast, true); });
  std::printf("  corners: %zu\n", kps.size());
  time("cv::FAST level 0, th=minThFAST", [&] { cv::FAST(left, kps, s.min_th_fast, true); });
  std::printf("  corners: %zu\n", kps.size());
  time("pyramid", [&] { (void)extractor.build_pyramid(left); });
  cv::Mat blurred;
  time("GaussianBlur level 0", [&] { cv::GaussianBlur(left, blurred, cv::Size(7, 7), 2, 2); });
  time("detect_level 0", [&] { (void)extractor.detect_level(left, 0, 400); });
  ExtractedFeatures lf, rf;
  time("stvo extract (left)", [&] { lf = extractor.extract(left); });
  std::printf("  keypoints: %zu\n", lf.keypoints.size());
  rf = extractor.extract(right);
  const StereoCamera camera{721.5377, 721.5377, 609.5593, 172.854, 0.5371, left.cols, left.rows};
  StereoMeasurements m;
  time("stereo matching", [&] {
    m = match_stereo(lf.keypoints, lf.descriptors, lf.pyramid, rf.keypoints, rf.descriptors,
                     rf.pyramid, extractor.scales(), camera, StereoOptions{});
  });
  std::printf("  stereo matches: %d\n", m.matched);
  auto orb = cv::ORB::create(s.n_features, static_cast<float>(s.scale_factor), s.n_levels);
  cv::Mat descriptors;
  time("cv::ORB detectAndCompute",
       [&] { orb->detectAndCompute(left, cv::noArray(), kps, descriptors); });
  return 0;
}
