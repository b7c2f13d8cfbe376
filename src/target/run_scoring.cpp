#include "target/run_scoring.hpp"

#include <cmath>

#include "core/input_error.hpp"
#include "target/pose_frames.hpp"
#include "traj/ape.hpp"
#include "traj/trajectory_digest.hpp"
#include "traj/trajectory_io.hpp"

namespace slamtune::target {

std::shared_ptr<const traj::Trajectory> GroundTruthCache::get(const std::filesystem::path& file,
                                                              traj::TrajectoryFormat format) {
  std::lock_guard lock(mutex_);
  auto& entry = cache_[file];
  if (!entry) entry = std::make_shared<const traj::Trajectory>(traj::read_trajectory(file, format));
  return entry;
}

void score_run(RunResult& result, const SequenceRef& sequence, GroundTruthCache& truths,
               const ScoreOptions& options) {
  result.metrics["frames_expected"] = result.frames_expected;
  result.metrics["frames_tracked"] = result.frames_tracked;
  if (result.frames_expected > 0)
    result.metrics["tracked_fraction"] =
        static_cast<double>(result.frames_tracked) / static_cast<double>(result.frames_expected);
  if (result.outcome != Outcome::ok || !result.trajectory) return;
  // Two repeats with the same digest are copies: a deterministic target (method/determinism).
  result.metrics["trajectory_digest"] = traj::trajectory_digest(*result.trajectory);
  if (!sequence.ground_truth) return;

  const auto truth = truths.get(*sequence.ground_truth, sequence.ground_truth_stamped
                                                            ? traj::TrajectoryFormat::euroc
                                                            : traj::TrajectoryFormat::kitti);
  const auto [reference, estimate] =
      pair_with_ground_truth(*truth, sequence, *result.trajectory, result.frame_of);

  traj::ApeOptions ape;
  ape.alignment = options.alignment;
  ape.keep_errors = false;
  traj::ApeResult ate;
  try {
    ate = traj::evaluate_ape(reference, estimate, ape);
  } catch (const std::exception& e) {  // e.g. too few or degenerate poses to align
    result.outcome = Outcome::invalid_trajectory;
    result.cause = std::string("cannot be scored: ") + e.what();
    return;
  }
  if (!std::isfinite(ate.stats.rmse)) {
    result.outcome = Outcome::invalid_trajectory;
    result.cause = "the trajectory gives a non-finite ATE";
    return;
  }
  result.metrics["ate_rmse"] = ate.stats.rmse;
  result.metrics["ate_mean"] = ate.stats.mean;
  result.metrics["ate_median"] = ate.stats.median;
  result.metrics["ate_std"] = ate.stats.std;
  result.metrics["ate_min"] = ate.stats.min;
  result.metrics["ate_max"] = ate.stats.max;
  result.metrics["ate_n"] = ate.n;
  result.metrics["alignment"] = std::string(traj::to_string(options.alignment));
}

}  // namespace slamtune::target
