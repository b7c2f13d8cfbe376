#pragma once
// The text files of the KITTI odometry layout that a synthetic sequence writes beside its
// images: calib.txt and times.txt (poses.txt is written by traj::write_kitti).

#include <filesystem>
#include <vector>

#include "synth/stereo_rig.hpp"

namespace slamtune::synth {

// "P0: ..." to "P3: ...", 12 numbers each (3x4 row-major). P1 = K [I | -baseline e_x], so
// P1[0][3] = -fx * baseline as in KITTI. There are no colour cameras: P2 = P0, P3 = P1.
void write_kitti_calib(const std::filesystem::path& file, const StereoRig& rig);
// One time in seconds per line, "%e" style as KITTI.
void write_kitti_times(const std::filesystem::path& file, const std::vector<double>& times);

}  // namespace slamtune::synth
