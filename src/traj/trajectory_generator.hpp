#pragma once
// Synthetic trajectory pairs for tests, benchmarks and the first-run demo: a smooth
// car-like loop (ground truth) and an estimate of it with scale error, a rigid offset, drift
// and noise, all from one seed.

#include <cstddef>
#include <cstdint>

#include "traj/trajectory.hpp"

namespace slamtune::traj {

struct GeneratorOptions {
  std::size_t poses = 1000;
  double frame_interval = 0.1;  // seconds between poses (stamps start at 1e9 s, like ROS time)
  double speed = 10.0;          // metres per second along the path
  std::uint64_t seed = 1;
  // Estimate = scale * (rigid offset * ground truth) + random-walk drift + white noise.
  double scale = 1.02;
  double drift_per_step = 0.002;    // metres, standard deviation of the random-walk step
  double noise = 0.02;              // metres, white noise on positions
  double rotation_noise_deg = 0.2;  // white noise on orientations
};

struct TrajectoryPair {
  Trajectory reference;
  Trajectory estimate;
};

// Ground truth: a closed loop of varying curvature with gentle height changes, yaw along the
// direction of travel (a KITTI-like drive). Both trajectories carry the same stamps.
TrajectoryPair generate_trajectory_pair(const GeneratorOptions& options = {});

}  // namespace slamtune::traj
