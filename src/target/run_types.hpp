#pragma once
// The values a target run takes and gives: which part of which sequence, with what seed, and
// what came out of it (outcome, cause, process figures, the estimated trajectory, metrics).

#include <Eigen/Geometry>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dataset/stereo_sequence.hpp"
#include "target/outcome.hpp"
#include "target/process.hpp"
#include "traj/association.hpp"
#include "traj/trajectory.hpp"

namespace slamtune::target {

// A sequence as a target sees it: a folder, a frame range of its files and the ground truth.
struct SequenceRef {
  std::string name;
  std::filesystem::path path;
  std::size_t total_frames = 0;  // frames on disk
  std::size_t first_frame = 0;   // frames [first_frame, end_frame) are used
  std::size_t end_frame = 0;
  std::vector<double> times;                          // per used frame, seconds (may be empty)
  std::optional<std::filesystem::path> ground_truth;  // KITTI poses, one line per file index
  // ASL sequences: the ground truth is a stamped body-frame trajectory (EuRoC CSV, ~200 Hz),
  // paired with the frames' times by evo's rule (offset and maximum difference below), and
  // estimates are body-frame poses; a target whose program writes camera poses moves them by
  // body_from_camera (the rectified left camera in the body frame) when it reads them.
  bool ground_truth_stamped = false;
  traj::AssociationOptions ground_truth_association;
  std::optional<Eigen::Isometry3d> body_from_camera;
  // How the sequence was opened (ASL: the rectification's alpha): a target that opens it again,
  // or has its program open it (stvo --rectify-alpha), uses the same.
  dataset::SequenceOptions open_options;

  std::size_t frame_count() const { return end_frame - first_frame; }
  bool is_whole() const { return first_frame == 0 && end_frame == total_frames; }
};

// From an opened dataset sequence (its range becomes the run's frame range).
SequenceRef sequence_ref(const dataset::StereoSequence& sequence, std::string name = {});

struct RunOptions {
  std::uint64_t seed = 0;
  double fidelity = 1.0;
  std::filesystem::path workdir;              // created if absent; everything of the run goes there
  const std::atomic<bool>* cancel = nullptr;  // Ctrl-C of the tuner
};

struct RunResult {
  Outcome outcome = Outcome::crashed;
  std::string cause;  // empty for ok
  std::optional<int> exit_code;
  std::optional<int> signal;
  ProcessResult process;
  std::filesystem::path workdir;
  std::filesystem::path stdout_log;
  std::filesystem::path stderr_log;
  std::filesystem::path trajectory_file;
  std::string stderr_tail;
  std::size_t frames_expected = 0;
  std::size_t frames_tracked = 0;
  // The estimate, pose k belonging to used frame `frame_of[k]` (0-based within the range).
  std::optional<traj::Trajectory> trajectory;
  std::vector<std::size_t> frame_of;
  nlohmann::json metrics = nlohmann::json::object();  // filled by score_run for ok runs
  nlohmann::json target_stats;  // what the target reported about itself (stvo --stats), if any
};

}  // namespace slamtune::target
