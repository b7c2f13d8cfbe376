#pragma once
// Everything that decides a synthetic sequence. The same options (seed included) always give
// byte-identical images and poses, whatever the number of threads.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "dataset/camera_lens.hpp"
#include "synth/photon_transfer.hpp"

namespace slamtune::synth {

enum class TrajectoryKind { straight, curves, loop };

// What is written: the KITTI odometry layout (rectified pinhole images at 10 Hz, poses of the
// left camera) or the EuRoC MAV ASL layout (distorted, unrectified images at 20 Hz, ground truth
// of the body frame at 200 Hz; synth/euroc_sequence.hpp).
enum class SynthLayout { kitti, euroc };
// "kitti" | "euroc"; anything else throws InputError naming --layout.
SynthLayout synth_layout_from_string(const std::string& name);
std::string to_string(SynthLayout layout);
// "pinhole" | "radtan" | "equidistant"; anything else throws InputError naming --camera-model.
dataset::DistortionModel camera_model_from_string(const std::string& name);

// "straight" | "curves" | "loop"; anything else throws InputError naming --trajectory.
TrajectoryKind trajectory_kind_from_string(const std::string& name);
std::string to_string(TrajectoryKind kind);

struct SynthOptions {
  SynthLayout layout = SynthLayout::kitti;
  // The euroc layout's lens: none (pinhole), radial_tangential (EuRoC) or equidistant (TUM-VI).
  dataset::DistortionModel camera_model = dataset::DistortionModel::radial_tangential;
  // Camera geometry: "kitti" (1241x376) or "small" (640x192) in the kitti layout, "euroc"
  // (752x480) or "small" (376x240) in the euroc layout.
  std::string preset = "kitti";
  int frames = 200;  // stereo pairs, at 10 Hz (~1 m apart at ~10 m/s)
  TrajectoryKind trajectory = TrajectoryKind::curves;
  std::uint64_t seed = 1;
  // Folder of PNG/JPG photographs mapped onto the surfaces instead of procedural textures;
  // empty = procedural textures only.
  std::filesystem::path textures_dir;
  double noise_sigma = 1.0;     // Gaussian sensor noise, grey levels (0 = none)
  double exposure_drift = 0.0;  // relative amplitude of slow exposure changes (0.2 = +-20 %)
  bool motion_blur = false;     // average sub-frames over the exposure time
  // A camera in poor light (--light and the sensor's figures); none = the clean render's light.
  std::optional<PhotonTransfer> photon_transfer;
  int threads = 1;  // rendering threads; the output does not depend on it
  // Supersampling at geometric edges (samples per edge pixel: 1 disables anti-aliasing).
  int edge_samples = 4;
};

// Throws InputError naming the option and what to change when a value cannot be used.
void validate(const SynthOptions& options);

}  // namespace slamtune::synth
