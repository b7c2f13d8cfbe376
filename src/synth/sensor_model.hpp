#pragma once
// What the camera does to the light: exposure that drifts slowly over time (auto-exposure in
// changing light), mild vignetting, Gaussian read noise, and 8-bit quantisation. Noise values
// are a pure function of (seed, frame, camera, pixel), so images are reproducible bit for bit.

#include <cstdint>
#include <vector>

#include "synth/stereo_rig.hpp"

namespace slamtune::synth {

class SensorModel {
 public:
  SensorModel(const StereoRig& rig, double noise_sigma, double exposure_drift, std::uint64_t seed);

  // Exposure multiplier at time t: 1 without drift, else within 1 +- exposure_drift.
  double exposure_gain(double time) const;
  // Radiance (grey levels) -> 8-bit image, row-major.
  void expose(const std::vector<float>& radiance, double time, int frame, int camera,
              std::vector<std::uint8_t>& image) const;

 private:
  StereoRig rig_;
  double noise_sigma_;
  double exposure_drift_;
  std::uint64_t seed_;
  double phase_[3] = {0.0, 0.0, 0.0};
  std::vector<float> vignetting_;  // per pixel
  std::vector<float> gaussian_;    // a table of standard normal values, indexed by a hash
};

}  // namespace slamtune::synth
