#pragma once
// Runs stvo over a stereo sequence: every frame in range through StereoSlam, one pose per frame.

#include <functional>

#include "dataset/stereo_sequence.hpp"
#include "traj/trajectory.hpp"
#include "vo/run_stats.hpp"
#include "vo/settings.hpp"
#include "vo/stereo_camera.hpp"

namespace slamtune::vo {

struct SequenceRun {
  traj::Trajectory trajectory;  // stamped with the sequence's times; pose 0 = identity
  RunStats stats;
  bool lost_beyond_recovery = false;
};

StereoCamera camera_from(const dataset::StereoCalibration& calibration);

// Stops early (partial trajectory) when tracking is lost beyond recovery. `progress` (may be
// empty) is called after every frame with its index.
SequenceRun run_sequence(const dataset::StereoSequence& sequence, const Settings& settings,
                         std::uint64_t seed, int threads,
                         const std::function<void(std::size_t)>& progress = {});

}  // namespace slamtune::vo
