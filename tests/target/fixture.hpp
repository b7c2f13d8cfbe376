#pragma once
// A synthetic KITTI-odometry-style sequence for target tests: times.txt, poses.txt (a curve),
// and empty image files, in a fresh temporary folder.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "target/run_types.hpp"

namespace slamtune::testing {

inline std::filesystem::path program(const std::string& name) {
  return std::filesystem::path(SLAMTUNE_BINARY_DIR) / "bin" / name;
}

class TempDir {
 public:
  TempDir() {
    std::random_device device;
    path_ = std::filesystem::temp_directory_path() /
            ("slamtune-target-" + std::to_string(device()) + std::to_string(device()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// Writes a sequence of `frames` frames into dir/name and describes frames [first, end).
inline target::SequenceRef make_sequence(const std::filesystem::path& dir, std::size_t frames,
                                         std::size_t first = 0, std::size_t end = 0,
                                         const std::string& name = "seq") {
  const auto root = dir / name;
  std::filesystem::create_directories(root / "image_0");
  std::filesystem::create_directories(root / "image_1");
  std::ofstream times(root / "times.txt"), poses(root / "poses.txt");
  for (std::size_t i = 0; i < frames; ++i) {
    const double t = 0.1 * static_cast<double>(i);
    char stamp[32];
    std::snprintf(stamp, sizeof stamp, "%.6e", t);
    times << stamp << "\n";
    const double a = 0.05 * static_cast<double>(i);
    const double c = std::cos(a), s = std::sin(a);
    // Rotation about y (KITTI cameras drive along z), position on a circle of radius 20 m.
    poses << c << " 0 " << s << " " << 20.0 * std::sin(a) << " 0 1 0 "
          << 0.01 * static_cast<double>(i) << " " << -s << " 0 " << c << " "
          << 20.0 * (1.0 - std::cos(a)) << "\n";
    char image[32];
    std::snprintf(image, sizeof image, "%06zu.png", i);
    std::ofstream(root / "image_0" / image) << "png";
    std::ofstream(root / "image_1" / image) << "png";
  }
  target::SequenceRef ref;
  ref.name = name;
  ref.path = root;
  ref.total_frames = frames;
  ref.first_frame = first;
  ref.end_frame = end == 0 ? frames : end;
  for (std::size_t i = ref.first_frame; i < ref.end_frame; ++i)
    ref.times.push_back(0.1 * static_cast<double>(i));
  ref.ground_truth = root / "poses.txt";
  return ref;
}

}  // namespace slamtune::testing
