#pragma once
// The library entry point of synth: renders a whole stereo sequence with exact ground truth
// into a folder in the KITTI odometry layout:
//   image_0/000000.png ...  left camera, 8-bit grey
//   image_1/000000.png ...  right camera
//   times.txt  calib.txt  poses.txt (left camera, first pose identity)  synth.yaml (the options)
// With options.layout == euroc it writes the EuRoC MAV ASL layout instead (euroc_sequence.hpp).
// Other layers' tests call it to make a small sequence in a temporary folder.

#include <filesystem>
#include <functional>

#include "synth/stereo_rig.hpp"
#include "synth/synth_options.hpp"

namespace slamtune::synth {

struct SequenceSummary {
  int frames = 0;
  double path_length = 0.0;     // metres driven
  double seconds_total = 0.0;   // wall time of the whole generation
  double seconds_render = 0.0;  // of which ray casting
  double seconds_write = 0.0;   // of which PNG encoding and writing
  int primitives = 0;           // objects in the street
  StereoRig rig;
};

// Called after each frame is written (frame index, frame count), e.g. for a progress line.
using ProgressCallback = std::function<void(int, int)>;

// Throws InputError for unusable options or an output folder that cannot be written.
SequenceSummary generate_sequence(const SynthOptions& options, const std::filesystem::path& out_dir,
                                  const ProgressCallback& progress = {});

// The synth.yaml text recording every option (and the rig) a sequence was made with.
std::string options_yaml(const SynthOptions& options, const StereoRig& rig);

}  // namespace slamtune::synth
