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

// A uniform number in (0, 1), never 0 or 1 (the samplers take its logarithm).
double open_unit(PixelStream& stream) {
  return (static_cast<double>(stream() >> 11) + 0.5) * 0x1p-53;
}

// An exact Poisson sample. Every pixel has its own mean, so the sampler must be cheap to set
// up: libstdc++'s std::poisson_distribution spends two lgamma calls per pixel (~120 ns; a 50-frame
// small sequence took 2.5 s instead of 1.05). Below a mean of 10: Knuth's product of uniforms
// (at most ~mean + 1 uniforms). From 10: Hormann's transformed rejection with squeeze (PTRS,
// "The transformed rejection method for generating Poisson random variables", 1993), which
// accepts about 86 % of the samples without the logarithm of a factorial.
long long poisson(double mean, PixelStream& stream) {
  if (mean <= 0.0) return 0;
  if (mean < 10.0) {
    const double limit = std::exp(-mean);
    long long k = 0;
    double product = open_unit(stream);
    while (product > limit) {
      ++k;
      product *= open_unit(stream);
    }
    return k;
  }
  const double root = std::sqrt(mean);
  const double log_mean = std::log(mean);
  const double b = 0.931 + 2.53 * root;
  const double a = -0.059 + 0.02483 * b;
  const double inverse_alpha = 1.1239 + 1.1328 / (b - 3.4);
  const double v_r = 0.9277 - 3.6224 / (b - 2.0);
  for (;;) {
    const double u = open_unit(stream) - 0.5;
    const double v = open_unit(stream);
    const double us = 0.5 - std::abs(u);
    const double k = std::floor((2.0 * a / us + b) * u + mean + 0.43);
    if (us >= 0.07 && v <= v_r) return static_cast<long long>(k);
    if (k < 0.0 || (us < 0.013 && v > us)) continue;
    if (std::log(v) + std::log(inverse_alpha) - std::log(a / (us * us) + b) <=
        -mean + k * log_mean - std::lgamma(k + 1.0))
      return static_cast<long long>(k);
  }
}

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
  auto electrons = static_cast<double>(poisson(mean_electrons, stream));
  if (model.read_noise > 0.0) {
    std::normal_distribution<double> read(0.0, model.read_noise);
    electrons += read(stream);
  }
  return static_cast<float>(model.gain * electrons / model.electrons_per_level);
}

}  // namespace slamtune::synth
