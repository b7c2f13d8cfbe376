#include "synth/synth_options.hpp"

#include <cmath>

#include "core/input_error.hpp"

namespace slamtune::synth {

TrajectoryKind trajectory_kind_from_string(const std::string& name) {
  if (name == "straight") return TrajectoryKind::straight;
  if (name == "curves") return TrajectoryKind::curves;
  if (name == "loop") return TrajectoryKind::loop;
  throw InputError("--trajectory", 0,
                   "unknown trajectory '" + name + "': use straight, curves or loop");
}

std::string to_string(TrajectoryKind kind) {
  switch (kind) {
    case TrajectoryKind::straight:
      return "straight";
    case TrajectoryKind::curves:
      return "curves";
    case TrajectoryKind::loop:
      return "loop";
  }
  return "curves";
}

SynthLayout synth_layout_from_string(const std::string& name) {
  if (name == "kitti") return SynthLayout::kitti;
  if (name == "euroc") return SynthLayout::euroc;
  throw InputError("--layout", 0, "unknown layout '" + name + "': use kitti or euroc");
}

std::string to_string(SynthLayout layout) {
  return layout == SynthLayout::euroc ? "euroc" : "kitti";
}

dataset::DistortionModel camera_model_from_string(const std::string& name) {
  if (name == "pinhole") return dataset::DistortionModel::none;
  if (name == "radtan") return dataset::DistortionModel::radial_tangential;
  if (name == "equidistant") return dataset::DistortionModel::equidistant;
  throw InputError("--camera-model", 0,
                   "unknown camera model '" + name + "': use pinhole, radtan or equidistant");
}

void validate(const SynthOptions& options) {
  if (options.layout == SynthLayout::euroc) {
    if (options.preset != "euroc" && options.preset != "small")
      throw InputError("--preset", 0,
                       "unknown preset '" + options.preset +
                           "' for the euroc layout: use euroc (752x480) or small (376x240)");
  } else if (options.preset != "kitti" && options.preset != "small") {
    throw InputError("--preset", 0, "unknown preset '" + options.preset + "': use kitti or small");
  }
  if (options.frames < 1 || options.frames > 1000000)
    throw InputError(
        "--frames", 0,
        "must be between 1 and 1000000 stereo pairs, got " + std::to_string(options.frames));
  // 60 m of street: 60 frames at 10 Hz (kitti), 119 at 20 Hz (euroc).
  const int loop_frames = options.layout == SynthLayout::euroc ? 119 : 60;
  if (options.trajectory == TrajectoryKind::loop && options.frames < loop_frames)
    throw InputError("--frames", 0,
                     "a loop needs at least " + std::to_string(loop_frames) +
                         " frames (60 m of street) to close, got " +
                         std::to_string(options.frames));
  if (!std::isfinite(options.noise_sigma) || options.noise_sigma < 0.0 ||
      options.noise_sigma > 50.0)
    throw InputError("--noise", 0, "sigma must be between 0 and 50 grey levels");
  if (!std::isfinite(options.exposure_drift) || options.exposure_drift < 0.0 ||
      options.exposure_drift > 0.8)
    throw InputError("--exposure-drift", 0,
                     "amplitude must be between 0 (off) and 0.8 (+-80 % exposure)");
  if (options.photon_transfer) validate(*options.photon_transfer);
  if (options.threads < 1 || options.threads > 256)
    throw InputError("--threads", 0, "must be between 1 and 256");
  if (options.edge_samples < 1 || options.edge_samples > 16)
    throw InputError("--edge-samples", 0, "must be between 1 (no anti-aliasing) and 16");
  if (!options.textures_dir.empty() && !std::filesystem::is_directory(options.textures_dir))
    throw InputError(options.textures_dir.string(), 0,
                     "--textures must be a folder of PNG or JPG photographs");
}

}  // namespace slamtune::synth
