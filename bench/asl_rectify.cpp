// Rectification speed and memory of ASL sequences (EuRoC/TUM-VI layout), the goals of issue 35:
// rectifying a 752x480 stereo pair >= 300 pairs/s on one core with the maps precomputed, and a
// sequence read as a stream (memory does not grow with its length). Prints:
//   - the one-off cost of the two rectification maps;
//   - rectification alone (two cv::remap) on decoded pairs, pairs/s of thread CPU time;
//   - reading end to end (PNG decoding + rectification) over `passes` passes of the sequence,
//     pairs/s, and the resident memory after the first pass and after the last.
// Without --sequence it renders a synthetic EuRoC sequence first (slamtune synth --layout euroc).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <opencv2/core/utility.hpp>
#include <string>

#include "bench_cli.hpp"
#include "dataset/asl_sequence.hpp"
#include "dataset/stereo_images.hpp"
#include "dataset/stereo_rectification.hpp"
#include "synth/euroc_sequence.hpp"
#include "synth/sequence_generator.hpp"

namespace {

double thread_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double resident_mb() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return static_cast<double>(resident) * 4096.0 / 1048576.0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Rectification speed and memory of ASL sequences (issue 35's goals)", "asl_rectify"};
  std::string sequence_dir, model = "radtan";
  int frames = 60, passes = 5, repeats = 2000;
  app.add_option("--sequence", sequence_dir,
                 "an ASL sequence (folder with mav0/); default: render a synthetic one");
  app.add_option("--camera-model", model, "lens of the synthetic sequence")
      ->check(CLI::IsMember({"pinhole", "radtan", "equidistant"}))
      ->capture_default_str();
  app.add_option("--frames", frames, "stereo pairs of the synthetic sequence (752x480)")
      ->check(slamtune::bench::at_least(1))
      ->capture_default_str();
  app.add_option("--passes", passes, "passes over the sequence when reading end to end")
      ->check(slamtune::bench::at_least(1))
      ->capture_default_str();
  app.add_option("--repeats", repeats, "pairs rectified for the remap-only figure")
      ->check(slamtune::bench::at_least(1))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  cv::setNumThreads(1);  // one core: cv::remap would otherwise split rows over threads

  std::filesystem::path folder = sequence_dir;
  if (folder.empty()) {
    folder = std::filesystem::temp_directory_path() / ("slamtune-asl-rectify-" + model);
    slamtune::synth::SynthOptions options;
    options.layout = slamtune::synth::SynthLayout::euroc;
    options.preset = "euroc";
    options.camera_model = slamtune::synth::camera_model_from_string(model);
    options.frames = frames;
    options.edge_samples = 1;
    options.threads = 2;
    const auto t0 = wall_seconds();
    slamtune::synth::generate_sequence(options, folder);
    std::printf("rendered %d synthetic %s pairs into %s in %.1f s\n", frames, model.c_str(),
                folder.c_str(), wall_seconds() - t0);
  }
  const double rss_before = resident_mb();
  const auto sequence = slamtune::dataset::open_stereo_sequence(folder);
  const auto& rectifier = *sequence.rectifier;
  std::printf("sequence: %zu pairs, %dx%d\n", sequence.frame_count(), sequence.calibration.width,
              sequence.calibration.height);

  double t = thread_seconds();
  rectifier.prepare_maps();
  std::printf("maps (once per sequence): %.1f ms\n", 1e3 * (thread_seconds() - t));

  const cv::Mat left = slamtune::dataset::load_gray_image(sequence.left_images.front());
  const cv::Mat right = slamtune::dataset::load_gray_image(sequence.right_images.front());
  cv::Mat left_rect, right_rect;
  rectifier.rectify(left, right, left_rect, right_rect);  // warm-up
  t = thread_seconds();
  for (int i = 0; i < repeats; ++i) rectifier.rectify(left, right, left_rect, right_rect);
  const double remap = thread_seconds() - t;
  std::printf("rectification alone: %.0f pairs/s on one core (%.3f ms per pair)   goal >= 300\n",
              repeats / remap, 1e3 * remap / repeats);

  double rss_first = 0.0;
  t = thread_seconds();
  const double w = wall_seconds();
  std::size_t pairs = 0;
  for (int pass = 0; pass < passes; ++pass) {
    for (std::size_t i = 0; i < sequence.frame_count(); ++i, ++pairs)
      (void)slamtune::dataset::load_stereo_images(sequence, i);
    if (pass == 0) rss_first = resident_mb();
  }
  const double cpu = thread_seconds() - t;
  std::printf(
      "read end to end (PNG decode + rectify): %zu pairs, %.0f pairs/s CPU, %.0f pairs/s wall\n",
      pairs, static_cast<double>(pairs) / cpu, static_cast<double>(pairs) / (wall_seconds() - w));
  std::printf(
      "resident memory: %.1f MB before opening, %.1f MB after pass 1, %.1f MB after pass %d\n",
      rss_before, rss_first, resident_mb(), passes);
  return 0;
}
