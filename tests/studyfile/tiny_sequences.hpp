#pragma once
// Tiny sequences for the tests of a study's sequence keys.
//
// TinyAsl: an ASL folder (EuRoC layout, mav0/): 64x48 grey images
// through barrel-distorted radial-tangential lenses, the right camera turned a little about its
// y axis (so that the rectification's alpha changes the rectified intrinsics and projections),
// and a ground truth (state_groundtruth_estimate0) whose stamps are `truth_delay` seconds after
// the frames' stamps.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "dataset/image_file.hpp"

namespace slamtune::testing {

class TinyAsl {
 public:
  static constexpr std::int64_t kFirst = 1403636579763555584;  // ns
  static constexpr std::int64_t kStep = 50'000'000;            // 20 Hz

  explicit TinyAsl(int frames, double truth_delay = 0.007) {
    root_ = std::filesystem::temp_directory_path() /
            ("slamtune_tiny_asl_" + std::to_string(std::random_device{}()) + "_" +
             std::to_string(counter_++));
    const std::vector<std::uint8_t> pixels(64 * 48, 90);
    for (const char* camera : {"cam0", "cam1"}) {
      const auto dir = root_ / "mav0" / camera;
      std::filesystem::create_directories(dir / "data");
      std::ofstream csv(dir / "data.csv");
      csv << "#timestamp [ns],filename\n";
      for (int i = 0; i < frames; ++i) {
        const auto stamp = std::to_string(kFirst + i * kStep);
        csv << stamp << "," << stamp << ".png\n";
        dataset::write_gray_png(dir / "data" / (stamp + ".png"), pixels.data(), 64, 48, 64);
      }
    }
    std::ofstream(root_ / "mav0" / "cam0" / "sensor.yaml") << sensor(0.0, 0.0);
    std::ofstream(root_ / "mav0" / "cam1" / "sensor.yaml") << sensor(0.1, 0.02);
    const auto truth = root_ / "mav0" / "state_groundtruth_estimate0" / "data.csv";
    std::filesystem::create_directories(truth.parent_path());
    std::ofstream out(truth);
    out.precision(17);
    out << "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y "
           "[],q_RS_z []\n";
    const auto delay = static_cast<std::int64_t>(std::llround(truth_delay * 1e9));
    for (int i = 0; i < frames; ++i)
      out << kFirst + i * kStep + delay << ',' << 0.1 * i << ',' << 0.02 * i * i << ',' << 0.01 * i
          << ",1,0,0,0\n";
  }
  ~TinyAsl() {
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
  }
  TinyAsl(const TinyAsl&) = delete;
  TinyAsl& operator=(const TinyAsl&) = delete;
  // The folder holding mav0/.
  const std::filesystem::path& root() const { return root_; }

 private:
  // Camera x along the body's y, z along the body's z, at body y = `body_y`; `angle` turns it
  // about its own y axis.
  static std::string sensor(double body_y, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    std::ostringstream y;
    y.precision(17);
    y << "T_BS:\n  cols: 4\n  rows: 4\n  data: [0.0, -1.0, 0.0, 0.0, " << c << ", 0.0, " << s
      << ", " << body_y << ", " << -s << ", 0.0, " << c << ", 0.0, 0, 0, 0, 1]\n"
      << "rate_hz: 20\nresolution: [64, 48]\ncamera_model: pinhole\n"
      << "intrinsics: [60.0, 60.0, 31.5, 23.5]\ndistortion_model: radial-tangential\n"
      << "distortion_coefficients: [-0.05, 0.01, 0.0, 0.0]\n";
    return y.str();
  }
  static inline int counter_ = 0;
  std::filesystem::path root_;
};

// A KITTI odometry folder of `frames` 16x8 frames (image_0/, image_1/, times.txt, calib.txt,
// poses.txt), in `folder`.
inline void write_tiny_kitti(const std::filesystem::path& folder, int frames) {
  std::filesystem::create_directories(folder / "image_0");
  std::filesystem::create_directories(folder / "image_1");
  const std::vector<std::uint8_t> pixels(16 * 8, 128);
  std::ofstream times(folder / "times.txt"), poses(folder / "poses.txt");
  for (int i = 0; i < frames; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", i);
    for (const char* camera : {"image_0", "image_1"})
      dataset::write_gray_png(folder / camera / name, pixels.data(), 16, 8, 16);
    times << 0.1 * i << "\n";
    poses << "1 0 0 " << 0.1 * i << " 0 1 0 " << 0.02 * i * i << " 0 0 1 " << 0.01 * i << "\n";
  }
  std::ofstream(folder / "calib.txt") << "P0: 700 0 8 0 0 700 4 0 0 0 1 0\n"
                                         "P1: 700 0 8 -380 0 700 4 0 0 0 1 0\n";
}

}  // namespace slamtune::testing
