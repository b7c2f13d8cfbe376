#pragma once
// A synthetic sequence in the EuRoC MAV ASL layout, as a real visual-inertial rig records it:
//   mav0/cam0/{sensor.yaml, data.csv, data/<stamp_ns>.png}   left camera, 20 Hz
//   mav0/cam1/...                                             right camera
//   mav0/state_groundtruth_estimate0/data.csv                 body (IMU) frame, 200 Hz, EuRoC CSV
//   synth.yaml                                                the options
// The images are distorted by the chosen lens model (rendered through it, synth/lens_render.hpp)
// and unrectified: the right camera is turned slightly against the left one. Both cameras sit
// in the body frame at non-identity T_BS (a lever arm and a rotation), and the ground truth is
// the body's pose in a z-up world, so every step a real EuRoC sequence needs - rectification,
// T_BS, association of 200 Hz ground truth with 20 Hz frames - is exercised.

#include <cstdint>
#include <filesystem>

#include "dataset/asl_sensor.hpp"
#include "synth/sequence_generator.hpp"

namespace slamtune::synth {

inline constexpr double kEurocCameraRate = 20.0;        // Hz
inline constexpr double kEurocGroundTruthRate = 200.0;  // Hz
// The first frame's stamp (ns since 1970), not a round number, so that nanoseconds matter.
inline constexpr std::int64_t kEurocFirstStamp = 1403636579763555584;

struct EurocRig {
  dataset::AslCameraSensor left;
  dataset::AslCameraSensor right;
};
// The two cameras of a preset ("euroc" 752x480, "small" 376x240) with the given lens model.
EurocRig euroc_rig(const std::string& preset, dataset::DistortionModel model);

// Called by generate_sequence for options.layout == euroc.
SequenceSummary generate_euroc_sequence(const SynthOptions& options,
                                        const std::filesystem::path& out_dir,
                                        const ProgressCallback& progress);

}  // namespace slamtune::synth
