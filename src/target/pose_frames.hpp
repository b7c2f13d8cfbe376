#pragma once
// Which frame of the run's range each pose of an estimate belongs to, and the ground truth of
// exactly those frames. A SLAM system may skip frames it lost (ORB-SLAM2 leaves them out of
// CameraTrajectory.txt), so pairing by index is only right for one pose per frame; the run's
// ATE and every plot of the run pair poses through this one function.

#include <cstddef>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "target/run_types.hpp"
#include "traj/trajectory.hpp"
#include "traj/trajectory_io.hpp"

namespace slamtune::target {

// Reads a run's estimate for pairing with its frames, quietly (the run records the outcome).
// Poses are paired with frames one to one, so of several poses with the same stamp only the
// first is kept; the trajectory verbs keep them all, as evo does, for its figures.
traj::Trajectory read_run_estimate(const std::filesystem::path& file,
                                   traj::TrajectoryFormat format);

// Frame index within [0, sequence.frame_count()) per pose, strictly increasing. With stamps
// (TUM output) and sequence times, the frame with the nearest time (within 0.01 s); otherwise
// the first frames in order (KITTI output has no stamps; trackers write one line per tracked
// frame). A string is the reason the trajectory cannot be paired (the run is invalid).
std::variant<std::vector<std::size_t>, std::string> frames_of_poses(
    const traj::Trajectory& estimate, const SequenceRef& sequence);

// The ground-truth poses of those frames (file indices offset by the range's first frame),
// without stamps: the pairs are by frame already. Throws InputError when the ground truth is
// shorter than the range (a problem of the sequence, not of the run).
traj::Trajectory ground_truth_of_frames(const traj::Trajectory& truth, const SequenceRef& sequence,
                                        const std::vector<std::size_t>& frame_of);

// The estimate's poses and the ground truth's, pair by pair, for an APE. KITTI-style ground
// truth (a pose per file index): ground_truth_of_frames. Stamped ground truth (ASL): the
// frames' times (sequence.times of frame_of) are associated with the truth's stamps by
// sequence.ground_truth_association (evo's rule by default: nearest stamp within 0.01 s); frames
// without a ground-truth pose that close are left out, as evo leaves them out. Throws
// InputError when no frame has one (a problem of the sequence, not of the run).
struct PosePairs {
  traj::Trajectory reference;
  traj::Trajectory estimate;
};
PosePairs pair_with_ground_truth(const traj::Trajectory& truth, const SequenceRef& sequence,
                                 const traj::Trajectory& estimate,
                                 const std::vector<std::size_t>& frame_of);

}  // namespace slamtune::target
