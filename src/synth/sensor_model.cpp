#include "synth/sensor_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "core/random.hpp"

namespace slamtune::synth {
namespace {

constexpr std::size_t kGaussianTable = 1 << 16;

std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdULL;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ULL;
  x ^= x >> 33;
  return x;
}

}  // namespace

SensorModel::SensorModel(const StereoRig& rig, double noise_sigma, double exposure_drift,
                         std::uint64_t seed, std::optional<PhotonTransfer> photon_transfer)
    : rig_(rig),
      noise_sigma_(noise_sigma),
      exposure_drift_(exposure_drift),
      seed_(seed),
      photon_transfer_(photon_transfer) {
  Rng rng(derive_seed(seed, 0x73656e736f72ULL));
  std::uniform_real_distribution<double> unit(0.0, 2.0 * std::numbers::pi);
  for (double& p : phase_) p = unit(rng);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  gaussian_.resize(kGaussianTable);
  for (float& g : gaussian_) g = normal(rng);
  // Vignetting: brightness falls by ~12 % toward the image corners (cos^4-like).
  vignetting_.resize(static_cast<std::size_t>(rig.width) * rig.height);
  const double r_max2 = (rig.cx * rig.cx + rig.cy * rig.cy) / (rig.fx * rig.fx);
  for (int y = 0; y < rig.height; ++y)
    for (int x = 0; x < rig.width; ++x) {
      const double dx = (x - rig.cx) / rig.fx, dy = (y - rig.cy) / rig.fy;
      vignetting_[static_cast<std::size_t>(y) * rig.width + x] =
          static_cast<float>(1.0 - 0.12 * (dx * dx + dy * dy) / r_max2);
    }
}

double SensorModel::exposure_gain(double time) const {
  if (exposure_drift_ <= 0.0) return 1.0;
  // Three incommensurate slow waves (periods 7-31 s), normalised to stay within +-1.
  const double wave = (std::sin(2.0 * std::numbers::pi * time / 31.0 + phase_[0]) +
                       0.6 * std::sin(2.0 * std::numbers::pi * time / 13.0 + phase_[1]) +
                       0.3 * std::sin(2.0 * std::numbers::pi * time / 7.0 + phase_[2])) /
                      1.9;
  return 1.0 + exposure_drift_ * wave;
}

void SensorModel::expose(const std::vector<float>& radiance, double time, int frame, int camera,
                         std::vector<std::uint8_t>& image) const {
  const auto gain = static_cast<float>(exposure_gain(time));
  const auto sigma = static_cast<float>(noise_sigma_);
  image.resize(radiance.size());
  const std::uint64_t base =
      mix(seed_ ^ mix(static_cast<std::uint64_t>(frame) * 2 + static_cast<std::uint64_t>(camera)));
  // The photon noise has its own stream, so adding it leaves the Gaussian noise's values as
  // they were.
  const std::uint64_t photon_base = mix(base ^ 0x70686f746f6e73ULL);
  for (std::size_t i = 0; i < radiance.size(); ++i) {
    // Exposure and vignetting change how much light arrives, so they act before the shot noise.
    float value = radiance[i] * gain * vignetting_[i];
    if (photon_transfer_) value = sample_grey(*photon_transfer_, value, mix(photon_base + i));
    if (sigma > 0.0f) value += sigma * gaussian_[mix(base + i) >> 48];
    image[i] = static_cast<std::uint8_t>(std::clamp(value, 0.0f, 255.0f) + 0.5f);  // round
  }
}

}  // namespace slamtune::synth
