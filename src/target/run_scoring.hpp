#pragma once
// Scores a run: ATE of its trajectory against the sequence's ground truth, restricted to the
// run's frame range and to the frames the run tracked, after the chosen alignment (default
// SE(3), as for a stereo system). Only `ok` runs are scored; a failure keeps no number.

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

#include "target/run_types.hpp"
#include "traj/alignment.hpp"
#include "traj/trajectory.hpp"
#include "traj/trajectory_io.hpp"

namespace slamtune::target {

struct ScoreOptions {
  traj::AlignmentType alignment = traj::AlignmentType::se3;
};

// Ground-truth files read once and shared by every run (and thread) of a process.
class GroundTruthCache {
 public:
  // KITTI poses for a pose-per-frame ground truth, EuRoC CSV for a stamped one (ASL).
  std::shared_ptr<const traj::Trajectory> get(const std::filesystem::path& file,
                                              traj::TrajectoryFormat format);

 private:
  std::mutex mutex_;
  std::map<std::filesystem::path, std::shared_ptr<const traj::Trajectory>> cache_;
};

// Fills result.metrics (ate_rmse, ate_mean, ate_median, ate_std, ate_min, ate_max, ate_n,
// frames_tracked, frames_expected, tracked_fraction) for an ok run with ground truth, and
// trajectory_digest (traj/trajectory_digest.hpp) for every ok run with a trajectory. A run
// whose ATE is not finite becomes invalid_trajectory. Throws InputError when the ground truth
// is unreadable or shorter than the frame range (a problem of the sequence, not of the run).
void score_run(RunResult& result, const SequenceRef& sequence, GroundTruthCache& truths,
               const ScoreOptions& options = {});

}  // namespace slamtune::target
