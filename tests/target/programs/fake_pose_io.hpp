#pragma once
// Shared by the stand-in programs of the target tests: read KITTI poses, write them back with
// seeded noise. Deliberately independent of slamtune's own libraries, like a real SLAM system.
#include <array>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace fake {

using Pose = std::array<double, 12>;

inline std::vector<Pose> read_kitti(const std::string& path) {
  std::vector<Pose> poses;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    Pose pose{};
    bool complete = true;
    for (double& value : pose)
      if (!(fields >> value)) complete = false;
    if (complete) poses.push_back(pose);
  }
  return poses;
}

// Writes poses [first, first + count) of `truth` with Gaussian noise of `sigma` metres on the
// translation (elements 3, 7, 11), seeded, so the ATE is about sigma.
inline bool write_noisy(const std::string& path, const std::vector<Pose>& truth, std::size_t first,
                        std::size_t count, double sigma, unsigned long seed) {
  std::FILE* out = std::fopen(path.c_str(), "w");
  if (!out) return false;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  for (std::size_t i = first; i < first + count && i < truth.size(); ++i) {
    Pose pose = truth[i];
    for (const int t : {3, 7, 11}) pose[t] += sigma > 0 ? noise(rng) : 0.0;
    for (std::size_t k = 0; k < 12; ++k) std::fprintf(out, k ? " %.9g" : "%.9g", pose[k]);
    std::fprintf(out, "\n");
  }
  return std::fclose(out) == 0;
}

// "key: value" lines of a flat YAML (or OpenCV YAML) file.
inline std::string yaml_value(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key + ":", 0) != 0) continue;
    std::string value = line.substr(key.size() + 1);
    const auto start = value.find_first_not_of(" \t\"");
    const auto end = value.find_last_not_of(" \t\r\"");
    return start == std::string::npos ? "" : value.substr(start, end - start + 1);
  }
  return "";
}

}  // namespace fake
