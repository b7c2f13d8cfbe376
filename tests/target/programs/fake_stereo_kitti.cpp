// A stand-in for ORB-SLAM2's Examples/Stereo/stereo_kitti, honouring its contract exactly:
//   stereo_kitti path_to_vocabulary path_to_settings path_to_sequence
// reads SEQUENCE/times.txt and SEQUENCE/image_0/%06d.png, image_1/%06d.png, the OpenCV-YAML
// settings, and writes CameraTrajectory.txt (KITTI format, one line per tracked frame) in its
// working directory. Its "tracking" is the ground truth of the original sequence (found through
// FAKE_ORB_TRUTH, matched by time stamp) with noise growing with |iniThFAST - 12|; with
// iniThFAST > 40 it loses tracking half-way, like a real system with too few features.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "fake_pose_io.hpp"

namespace {

std::vector<double> read_times(const std::string& path) {
  std::vector<double> times;
  std::ifstream in(path);
  double t;
  while (in >> t) times.push_back(t);
  return times;
}

char frame_name[32];
const char* image(int index) {
  std::snprintf(frame_name, sizeof frame_name, "%06d.png", index);
  return frame_name;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr,
                 "Usage: ./stereo_kitti path_to_vocabulary path_to_settings path_to_sequence\n");
    return 1;
  }
  const std::string vocabulary = argv[1], settings = argv[2], sequence = argv[3];
  if (!std::ifstream(vocabulary)) {
    std::fprintf(stderr, "Wrong path to vocabulary. Failed to open at: %s\n", vocabulary.c_str());
    return 1;
  }
  std::ifstream settings_in(settings);
  std::string first_line;
  if (!settings_in || !std::getline(settings_in, first_line) || first_line != "%YAML:1.0") {
    std::fprintf(stderr, "Failed to open settings file at: %s\n", settings.c_str());
    return 1;
  }
  const std::string fast = fake::yaml_value(settings, "ORBextractor.iniThFAST");
  const std::string features = fake::yaml_value(settings, "ORBextractor.nFeatures");
  if (fast.empty() || features.empty()) {
    std::fprintf(stderr, "settings lack ORBextractor parameters\n");
    return 1;
  }
  const double ini_th_fast = std::atof(fast.c_str());
  const auto times = read_times(sequence + "/times.txt");
  if (times.empty()) {
    std::fprintf(stderr, "no times.txt in %s\n", sequence.c_str());
    return 1;
  }
  for (std::size_t i = 0; i < times.size(); ++i)
    for (const char* camera : {"/image_0/", "/image_1/"})
      if (::access((sequence + camera + image(static_cast<int>(i))).c_str(), R_OK) != 0) {
        std::fprintf(stderr, "Failed to load image at: %s%s%s\n", sequence.c_str(), camera,
                     image(static_cast<int>(i)));
        return 1;
      }
  const char* truth_dir = std::getenv("FAKE_ORB_TRUTH");
  if (!truth_dir) return 1;
  const auto truth = fake::read_kitti(std::string(truth_dir) + "/poses.txt");
  const auto truth_times = read_times(std::string(truth_dir) + "/times.txt");
  std::size_t first = 0;  // the original index of this folder's frame 0
  while (first < truth_times.size() && std::abs(truth_times[first] - times[0]) > 1e-6) ++first;
  std::size_t tracked = times.size();
  if (ini_th_fast > 40) tracked /= 2;
  std::printf("Start processing sequence ...\nImages in the sequence: %zu\n", times.size());
  const double sigma = 0.01 + 0.01 * std::abs(ini_th_fast - 12.0);
  return fake::write_noisy("CameraTrajectory.txt", truth, first, tracked, sigma, 7) ? 0 : 1;
}
