#include "target/run_types.hpp"

#include "dataset/stereo_sequence.hpp"

namespace slamtune::target {

SequenceRef sequence_ref(const dataset::StereoSequence& sequence, std::string name) {
  SequenceRef ref;
  ref.name = name.empty() ? sequence.path.filename().string() : std::move(name);
  if (ref.name.empty()) ref.name = sequence.path.parent_path().filename().string();
  ref.path = sequence.path;
  ref.total_frames = sequence.total_frames;
  ref.first_frame = sequence.range.begin;
  ref.end_frame = sequence.range.end;
  ref.times = sequence.times;
  ref.ground_truth = sequence.ground_truth;
  ref.ground_truth_stamped = sequence.ground_truth_stamped;
  ref.body_from_camera = sequence.body_from_camera;
  ref.open_options = sequence.options;
  return ref;
}

}  // namespace slamtune::target
