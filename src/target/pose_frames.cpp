#include "target/pose_frames.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/input_error.hpp"
#include "traj/association.hpp"

namespace slamtune::target {

namespace {

constexpr double kMaxStampDifference = 0.01;  // seconds, evo's default association tolerance

std::variant<std::vector<std::size_t>, std::string> frames_by_stamp(
    const traj::Trajectory& estimate, const std::vector<double>& times) {
  std::vector<std::size_t> frame_of;
  frame_of.reserve(estimate.size());
  for (std::size_t k = 0; k < estimate.size(); ++k) {
    const double t = estimate.stamps[k];
    const auto it = std::lower_bound(times.begin(), times.end(), t);
    auto best = static_cast<std::size_t>(it - times.begin());
    if (best == times.size() || (best > 0 && t - times[best - 1] < times[best] - t)) {
      best = best == 0 ? 0 : best - 1;
    }
    if (std::abs(times[best] - t) > kMaxStampDifference) {
      return "pose " + std::to_string(k + 1) + " has stamp " + std::to_string(t) +
             ", which matches no frame of the sequence";
    }
    if (!frame_of.empty() && best <= frame_of.back()) {
      return "two poses belong to the same frame (stamp " + std::to_string(t) + ")";
    }
    frame_of.push_back(best);
  }
  return frame_of;
}

}  // namespace

traj::Trajectory read_run_estimate(const std::filesystem::path& file,
                                   traj::TrajectoryFormat format) {
  traj::ReadOptions options;
  options.format = format;
  options.drop_duplicate_stamps = true;
  options.warn = [](const std::string&) {};
  return traj::read_trajectory(file, options);
}

std::variant<std::vector<std::size_t>, std::string> frames_of_poses(
    const traj::Trajectory& estimate, const SequenceRef& sequence) {
  if (estimate.has_stamps() && !sequence.times.empty()) {
    return frames_by_stamp(estimate, sequence.times);
  }
  const std::size_t expected = sequence.frame_count();
  if (estimate.size() > expected) {
    return "the trajectory has " + std::to_string(estimate.size()) +
           " poses but the run had only " + std::to_string(expected) + " frames";
  }
  std::vector<std::size_t> frame_of(estimate.size());
  for (std::size_t k = 0; k < frame_of.size(); ++k) frame_of[k] = k;
  return frame_of;
}

traj::Trajectory ground_truth_of_frames(const traj::Trajectory& truth, const SequenceRef& sequence,
                                        const std::vector<std::size_t>& frame_of) {
  if (truth.size() < sequence.end_frame) {
    throw InputError(sequence.ground_truth ? sequence.ground_truth->string() : sequence.name, 0,
                     "has " + std::to_string(truth.size()) + " poses, fewer than the " +
                         std::to_string(sequence.end_frame) + " frames the run covers");
  }
  std::vector<std::size_t> indices;
  indices.reserve(frame_of.size());
  for (const std::size_t frame : frame_of) indices.push_back(sequence.first_frame + frame);
  traj::Trajectory reference = truth.select(indices);
  reference.stamps.clear();
  return reference;
}

PosePairs pair_with_ground_truth(const traj::Trajectory& truth, const SequenceRef& sequence,
                                 const traj::Trajectory& estimate,
                                 const std::vector<std::size_t>& frame_of) {
  PosePairs pairs;
  if (!sequence.ground_truth_stamped) {
    pairs.reference = ground_truth_of_frames(truth, sequence, frame_of);
    pairs.estimate = estimate;
    pairs.estimate.stamps.clear();  // pairs are by frame already
    return pairs;
  }
  const std::string source =
      sequence.ground_truth ? sequence.ground_truth->string() : sequence.name;
  if (!truth.has_stamps())
    throw InputError(source, 0, "the ground truth of an ASL sequence must carry stamps");
  // The estimate stamped with its frames' times: whatever the target wrote, the frame decides.
  traj::Trajectory stamped;
  stamped.reserve(estimate.size(), true);
  for (std::size_t k = 0; k < estimate.size(); ++k) {
    const std::size_t frame = frame_of[k];
    if (frame >= sequence.times.size())
      throw InputError(source, 0, "the sequence has no time for frame " + std::to_string(frame));
    stamped.push_back(sequence.times[frame], estimate.positions[k], estimate.orientations[k]);
  }
  traj::AssociationOptions options = sequence.ground_truth_association;
  options.method = traj::AssociationMethod::evo;
  options.force_index = false;
  traj::Association association;
  try {
    association = traj::associate(truth, stamped, options);
  } catch (const InputError& e) {
    // traj's wording names ape's options; a run's association is the sequence's setting.
    throw InputError(source, 0,
                     fmt::format("no frame of sequence '{}' has a ground-truth pose within {} s "
                                 "of its stamp plus {} s: set the sequence's ground_truth: "
                                 "{{offset, max_diff}} in the study file (slamtune run: "
                                 "--gt-offset, --gt-max-diff) to pair them ({})",
                                 sequence.name,
                                 options.max_diff < 0 ? traj::default_max_diff(options.method)
                                                      : options.max_diff,
                                 options.offset, e.what()));
  }
  pairs.reference = traj::associated_reference(truth, association);
  pairs.estimate = traj::associated_estimate(stamped, association);
  pairs.reference.stamps.clear();
  pairs.estimate.stamps.clear();
  return pairs;
}

}  // namespace slamtune::target
