#pragma once
// A fingerprint of a trajectory's numbers, so that two runs can be told bit-identical without
// keeping both files: a target that gives the same trajectory for every seed (LIBVISO2 and many
// classical VO systems) makes its repeats copies of one observation, and the study must count
// them as one.

#include <string>

#include "traj/trajectory.hpp"

namespace slamtune::traj {

// 64-bit FNV-1a over the bytes of the stamps, positions and orientations (in that order, with
// their counts), as 16 lower-case hex digits. Equal trajectories give equal digests; a change
// of one bit in any number changes it. Not a cryptographic hash: it tells copies apart from
// runs that differ, nothing more.
std::string trajectory_digest(const Trajectory& trajectory);

}  // namespace slamtune::traj
