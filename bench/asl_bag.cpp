// `slamtune dataset from-bag` on a large ROS 1 bag, the goal of issue 35: a 2 GB bag converted
// with bounded memory (<= 300 MB) at >= 100 stereo pairs/s. Writes a bag of --pairs 752x480
// mono8 stereo pairs (the images of a short synthetic EuRoC sequence, repeated with new stamps)
// and a 200 Hz PoseStamped ground truth, then runs the slamtune program of this build on it
// under /usr/bin/time and prints the bag's size, the wall time, pairs/s and the peak resident
// memory of the conversion.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "bench_cli.hpp"
#ifdef SLAMTUNE_HAVE_ROSBAG
#include "bag/ros_bag_io.hpp"
#include "dataset/asl_stamps.hpp"
#include "dataset/image_file.hpp"
#include "synth/euroc_sequence.hpp"
#include "synth/sequence_generator.hpp"
#endif

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{"dataset from-bag on a large ROS 1 bag: pairs/s and peak memory", "asl_bag"};
  int pairs = 2800;
  std::string dir = (fs::temp_directory_path() / "slamtune-asl-bag").string();
  bool keep = false;
  app.add_option("--pairs", pairs, "stereo pairs in the bag (2800 at 752x480 is ~2 GB)")
      ->check(slamtune::bench::at_least(1))
      ->capture_default_str();
  app.add_option("--dir", dir, "working folder (the bag and the ASL folder)")
      ->capture_default_str();
  app.add_flag("--keep", keep, "keep the bag and the folder");
  CLI11_PARSE(app, argc, argv);
#ifndef SLAMTUNE_HAVE_ROSBAG
  std::fprintf(stderr, "asl_bag: built without ROS bag support (scripts/install-deps.sh)\n");
  return 2;
#else
  using namespace slamtune;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path source = fs::path(dir) / "source";
  synth::SynthOptions options;
  options.layout = synth::SynthLayout::euroc;
  options.preset = "euroc";
  options.frames = 10;
  options.edge_samples = 1;
  options.threads = 2;
  synth::generate_sequence(options, source);
  const auto root = source / "mav0";
  const auto left = dataset::read_asl_image_list(root / "cam0" / "data.csv");
  const auto right = dataset::read_asl_image_list(root / "cam1" / "data.csv");
  std::vector<dataset::GrayImage> images[2];
  for (std::size_t i = 0; i < left.size(); ++i) {
    images[0].push_back(dataset::read_gray_image(root / "cam0" / "data" / left[i].filename));
    images[1].push_back(dataset::read_gray_image(root / "cam1" / "data" / right[i].filename));
  }
  const fs::path bag_file = fs::path(dir) / "drive.bag";
  const auto start = std::chrono::steady_clock::now();
  {
    bag::BagWriter bag(bag_file.string());
    for (int i = 0; i < pairs; ++i) {
      const std::int64_t stamp = synth::kEurocFirstStamp + std::int64_t{i} * 50'000'000;
      for (std::size_t camera = 0; camera < 2; ++camera) {
        const auto& g = images[camera][static_cast<std::size_t>(i) % images[camera].size()];
        bag::BagImage image;
        image.stamp_ns = stamp;
        image.encoding = "mono8";
        image.width = static_cast<std::uint32_t>(g.width);
        image.height = static_cast<std::uint32_t>(g.height);
        image.step = image.width;
        image.data = g.pixels;
        bag.write_image(camera == 0 ? "/cam0/image_raw" : "/cam1/image_raw", image);
      }
      for (int k = 0; k < 10; ++k) {
        bag::BagPose pose;
        pose.stamp_ns = stamp + k * 5'000'000;
        pose.position[0] = 0.01 * (10 * i + k);
        bag.write_pose("/truth", bag::kPoseStampedType, pose);
      }
    }
    bag.close();
  }
  const double write_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("bag: %d pairs of 752x480 mono8, %.2f GB, written in %.1f s\n", pairs,
              static_cast<double>(fs::file_size(bag_file)) / 1e9, write_seconds);
  std::fflush(stdout);
  const fs::path out = fs::path(dir) / "asl";
  const fs::path timing = fs::path(dir) / "time.txt";
  const std::string command =
      "/usr/bin/time -f '%e %M' -o " + timing.string() + " " + SLAMTUNE_BINARY_DIR +
      "/bin/slamtune dataset from-bag " + bag_file.string() +
      " --left /cam0/image_raw --right /cam1/image_raw --groundtruth /truth --calibration " +
      (root / "cam0" / "sensor.yaml").string() + " --calibration " +
      (root / "cam1" / "sensor.yaml").string() + " --out " + out.string();
  const int status = std::system(command.c_str());
  double seconds = 0.0, peak_kb = 0.0;
  if (FILE* f = std::fopen(timing.c_str(), "r")) {
    if (std::fscanf(f, "%lf %lf", &seconds, &peak_kb) != 2) seconds = 0.0;
    std::fclose(f);
  }
  std::printf(
      "from-bag: exit %d, %.1f s, %.0f pairs/s (goal >= 100), peak resident %.0f MB "
      "(goal <= 300)\n",
      status, seconds, seconds > 0 ? pairs / seconds : 0.0, peak_kb / 1024.0);
  if (!keep) fs::remove_all(dir);
  return 0;
#endif
}
