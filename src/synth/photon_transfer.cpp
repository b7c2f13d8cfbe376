#include "synth/photon_transfer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "core/input_error.hpp"

namespace slamtune::synth {
namespace {

// splitmix64 as a UniformRandomBitGenerator: a whole stream from one 64-bit key, cheap to
// start per pixel (std::mt19937 would need 624 words of state per pixel).
class PixelStream {
 public:
  using result_type = std::uint64_t;
  explicit PixelStream(std::uint64_t key) : state_(key) {}
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }
  result_type operator()() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

 private:
  std::uint64_t state_;
};

bool within(double value, double low, double high) {
  return std::isfinite(value) && value >= low && value <= high;
}

}  // namespace

void validate(const PhotonTransfer& model) {
  if (!std::isfinite(model.light) || model.light <= 0.0 || model.light > 1.0)
    throw InputError("--light", 0,
                     "the fraction of the light reaching the sensor must be in (0, 1], got " +
                         std::to_string(model.light));
  if (!within(model.electrons_per_level, 0.01, 1.0e5))
    throw InputError("--electrons-per-level", 0,
                     "electrons per grey level must be between 0.01 and 100000, got " +
                         std::to_string(model.electrons_per_level));
  if (!within(model.read_noise, 0.0, 1.0e5))
    throw InputError("--read-noise", 0,
                     "read noise must be between 0 and 100000 electrons, got " +
                         std::to_string(model.read_noise));
  if (!within(model.gain, 0.01, 1000.0))
    throw InputError(
        "--gain", 0,
        "analogue gain must be between 0.01 and 1000, got " + std::to_string(model.gain));
}

float sample_grey(const PhotonTransfer& model, float grey_at_full_light, std::uint64_t key) {
  PixelStream stream(key);
  const double mean_electrons =
      model.light * model.electrons_per_level * std::max(0.0, double{grey_at_full_light});
  double electrons = 0.0;
  if (mean_electrons > 0.0) {
    // libstdc++'s Poisson sampler is exact (inversion below a mean of 12, Devroye's rejection
    // above); a fresh distribution per pixel keeps each pixel's draw independent of the others.
    std::poisson_distribution<long long> shot(mean_electrons);
    electrons = static_cast<double>(shot(stream));
  }
  if (model.read_noise > 0.0) {
    std::normal_distribution<double> read(0.0, model.read_noise);
    electrons += read(stream);
  }
  return static_cast<float>(model.gain * electrons / model.electrons_per_level);
}

}  // namespace slamtune::synth
