#include "synth/kitti_files.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>

#include "core/input_error.hpp"

namespace slamtune::synth {
namespace {

std::ofstream open_for_writing(const std::filesystem::path& file) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(file.string(), 0, "cannot write this file: check the --out folder");
  return out;
}

void check_written(std::ofstream& out, const std::filesystem::path& file) {
  out.flush();
  if (!out) throw InputError(file.string(), 0, "writing failed (disk full or not writable?)");
}

// printf "%e" with a given precision, independent of the C++ locale.
std::string scientific(double value, int precision) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*e", precision, value);
  return buffer;
}

}  // namespace

void write_kitti_calib(const std::filesystem::path& file, const StereoRig& rig) {
  std::ofstream out = open_for_writing(file);
  const double p0[12] = {rig.fx, 0.0, rig.cx, 0.0, 0.0, rig.fy, rig.cy, 0.0, 0.0, 0.0, 1.0, 0.0};
  double p1[12];
  std::copy(std::begin(p0), std::end(p0), std::begin(p1));
  p1[3] = -rig.fx * rig.baseline;
  const auto line = [&](const char* name, const double* p) {
    out << name << ":";
    for (int i = 0; i < 12; ++i) out << ' ' << scientific(p[i], 12);
    out << '\n';
  };
  line("P0", p0);
  line("P1", p1);
  line("P2", p0);
  line("P3", p1);
  check_written(out, file);
}

void write_kitti_times(const std::filesystem::path& file, const std::vector<double>& times) {
  std::ofstream out = open_for_writing(file);
  for (double t : times) out << scientific(t, 6) << '\n';
  check_written(out, file);
}

}  // namespace slamtune::synth
