// Times the stages of stvo's feature extraction on one stereo pair (CPU time, one thread):
//   stvo_extract [LEFT.png RIGHT.png] [repeats]   (--help)
// Default pair: frame 0 of ../shared/data/kitti-raw-2011_09_26_drive_0001. For comparison it
// also times OpenCV's cv::ORB with the same feature count.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "bench_cli.hpp"
#include "dataset/stereo_images.hpp"
#include "vo/orb_extractor.hpp"
#include "vo/run_stats.hpp"
#include "vo/settings.hpp"
#include "vo/stereo_matcher.hpp"

using namespace slamtune::vo;

int main(int argc, char** argv) {
  const std::filesystem::path drive =
      std::filesystem::path(SLAMTUNE_SHARED_DIR) / "data" / "kitti-raw-2011_09_26_drive_0001";
  CLI::App app{
      "Times the stages of stvo's feature extraction on one stereo pair (CPU time, one "
      "thread), next to OpenCV's cv::ORB with the same feature count.",
      "stvo_extract"};
  std::string left_file = (drive / "image_00/data/0000000000.png").string();
  std::string right_file = (drive / "image_01/data/0000000000.png").string();
  int repeats = 20;
  auto* left_option = app.add_option("LEFT", left_file, "left image of the stereo pair")
                          ->capture_default_str()
                          ->check(CLI::ExistingFile);
  auto* right_option = app.add_option("RIGHT", right_file, "right image of the same pair")
                           ->capture_default_str()
                           ->check(CLI::ExistingFile);
  left_option->needs(right_option);
  app.add_option("repeats", repeats, "timed calls per stage (after one untimed call)")
      ->capture_default_str()
      ->check(slamtune::bench::at_least(1));
  CLI11_PARSE(app, argc, argv);
  cv::setNumThreads(0);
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
