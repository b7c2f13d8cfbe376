#pragma once
// What the camera does to the light: exposure that drifts slowly over time (auto-exposure in
// changing light), mild vignetting, optionally a camera in poor light (photon shot noise, read
// noise and analogue gain: synth/photon_transfer.hpp), Gaussian noise in grey levels, and 8-bit
// quantisation, in that order. Noise values are a pure function of (seed, frame, camera,
// pixel), so images are reproducible bit for bit.

#include <cstdint>
#include <optional>
#include <vector>

#include "synth/photon_transfer.hpp"
#include "synth/stereo_rig.hpp"

namespace slamtune::synth {

class SensorModel {
 public:
  // Without `photon_transfer` the light is the clean render's (no shot noise).
  SensorModel(const StereoRig& rig, double noise_sigma, double exposure_drift, std::uint64_t seed,
              std::optional<PhotonTransfer> photon_transfer = std::nullopt);

  // Exposure multiplier at time t: 1 without drift, else within 1 +- exposure_drift.
  double exposure_gain(double time) const;
  // Vignetting: the share of the light reaching pixel `pixel` (row-major), 0.88-1.
  float relative_illumination(std::size_t pixel) const { return vignetting_[pixel]; }
  // Radiance (grey levels) -> 8-bit image, row-major.
  void expose(const std::vector<float>& radiance, double time, int frame, int camera,
              std::vector<std::uint8_t>& image) const;

 private:
  StereoRig rig_;
  double noise_sigma_;
  double exposure_drift_;
  std::uint64_t seed_;
  std::optional<PhotonTransfer> photon_transfer_;
  double phase_[3] = {0.0, 0.0, 0.0};
  std::vector<float> vignetting_;  // per pixel
  std::vector<float> gaussian_;    // a table of standard normal values, indexed by a hash
};

}  // namespace slamtune::synth
