#pragma once
// A camera in poor light, by the photon-transfer model. The clean render gives each pixel the
// grey level v it would have at full light (0-255 at gain 1). In poor light only the fraction
// `light` of those photons reach the sensor, so a pixel collects Poisson(light * K * v)
// electrons, K being the electrons per grey level (255 K is the full well). The read-out adds
// Gaussian read noise of `read_noise` electrons, and the analogue gain scales the result back
// to grey levels:
//   grey = gain * (Poisson(light * K * v) + Normal(0, read_noise)) / K
// so its mean is gain * light * v and its variance gain^2 * (light * v / K + read_noise^2 / K^2).
// With gain 1 (the default) the image is as dark as its light: a corner's contrast falls to
// `light` of its contrast at full light, while the shot noise falls only as sqrt(light).

#include <cstdint>

namespace slamtune::synth {

struct PhotonTransfer {
  double light = 1.0;                 // fraction of the full light reaching the sensor, (0, 1]
  double electrons_per_level = 20.0;  // K: electrons per grey level at gain 1 (full well 255 K)
  double read_noise = 3.0;            // electrons (standard deviation)
  double gain = 1.0;                  // analogue gain applied before the 8-bit conversion
};

// Throws InputError naming the option (--light, --electrons-per-level, --read-noise, --gain)
// and the range to use.
void validate(const PhotonTransfer& model);

// One sample of the model for a pixel (exact Poisson shot noise: photon_transfer.cpp says how)
// whose full-light grey level is `grey_at_full_light`, in grey levels before rounding. The random
// numbers are a pure function of `key`, so the same key gives the same value whatever the order in
// which pixels are drawn.
float sample_grey(const PhotonTransfer& model, float grey_at_full_light, std::uint64_t key);

}  // namespace slamtune::synth
