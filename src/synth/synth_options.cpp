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

void validate(const SynthOptions& options) {
  if (options.preset != "kitti" && options.preset != "small")
    throw InputError("--preset", 0, "unknown preset '" + options.preset + "': use kitti or small");
  if (options.frames < 1 || options.frames > 1000000)
    throw InputError(
        "--frames", 0,
        "must be between 1 and 1000000 stereo pairs, got " + std::to_string(options.frames));
  if (options.trajectory == TrajectoryKind::loop && options.frames < 60)
    throw InputError("--frames", 0,
                     "a loop needs at least 60 frames (60 m of street) to close, got " +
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
