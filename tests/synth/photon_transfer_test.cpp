// The low-light camera (synth/photon_transfer.hpp): a flat patch's mean and variance are the
// photon-transfer model's, its noise is seeded and the same for any thread count, and values
// the model cannot use are refused naming the option.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/input_error.hpp"
#include "synth/photon_transfer.hpp"
#include "synth/sensor_model.hpp"
#include "synth/sequence_generator.hpp"
#include "temp_folder.hpp"

namespace slamtune::synth {
namespace {

using testing::TempFolder;

struct PatchCase {
  PhotonTransfer model;
  double grey_at_full_light;  // the flat patch's clean render
  double noise_sigma;         // --noise, added after the gain
};

struct Moments {
  double mean_residual = 0.0;   // mean of (pixel - model mean)
  double mean_square = 0.0;     // mean of (pixel - model mean)^2
  double model_variance = 0.0;  // the model's variance, averaged over the pixels
  double model_fourth = 0.0;    // mean of the model variance squared (for the tolerance)
  std::size_t n = 0;
};

// Exposes a flat full-light patch of the whole small image and compares each pixel with the
// model's mean and variance there (vignetting makes both depend on the pixel).
Moments patch_moments(const PatchCase& c, std::uint64_t seed) {
  const StereoRig rig = rig_from_preset("small");
  const SensorModel sensor(rig, c.noise_sigma, 0.0, seed, c.model);
  const std::vector<float> flat(static_cast<std::size_t>(rig.width) * rig.height,
                                static_cast<float>(c.grey_at_full_light));
  std::vector<std::uint8_t> image;
  sensor.expose(flat, 0.0, 4, 0, image);
  const PhotonTransfer& m = c.model;
  const double k = m.electrons_per_level;
  Moments out;
  for (std::size_t i = 0; i < image.size(); ++i) {
    const double v = c.grey_at_full_light * sensor.relative_illumination(i);
    const double mean = m.gain * m.light * v;
    // Shot noise (Poisson: variance = mean electrons), read noise, the Gaussian --noise, and
    // the rounding to integers (Sheppard: + 1/12 when the spread is well above one level).
    const double variance =
        m.gain * m.gain * (m.light * v / k + m.read_noise * m.read_noise / (k * k)) +
        c.noise_sigma * c.noise_sigma + 1.0 / 12.0;
    const double r = image[i] - mean;
    out.mean_residual += r;
    out.mean_square += r * r;
    out.model_variance += variance;
    out.model_fourth += variance * variance;
  }
  out.n = image.size();
  const auto n = static_cast<double>(out.n);
  out.mean_residual /= n;
  out.mean_square /= n;
  out.model_variance /= n;
  out.model_fourth /= n;
  return out;
}

void expect_model_moments(const PatchCase& c, const char* what) {
  const Moments m = patch_moments(c, 11);
  const auto n = static_cast<double>(m.n);
  // Five standard errors of each sample statistic: the mean of n independent residuals has a
  // standard error sqrt(var / n); the mean square of near-normal residuals sqrt(2 var^2 / n).
  EXPECT_NEAR(m.mean_residual, 0.0, 5.0 * std::sqrt(m.model_variance / n)) << what;
  EXPECT_NEAR(m.mean_square, m.model_variance, 5.0 * std::sqrt(2.0 * m.model_fourth / n))
      << what << ": model variance " << m.model_variance;
}

TEST(PhotonTransfer, FlatPatchHasTheModelsMeanAndVariance) {
  // Shot noise alone: 0.5 of a grey-100 patch at 2.5 e-/level is Poisson(125 e-), i.e. mean 50
  // grey levels with variance 20. (An integer K would put the values on a lattice of 1/K
  // levels whose halves all round up: a bias of the 8-bit rounding, not of the model.)
  expect_model_moments({{0.5, 2.5, 0.0, 1.0}, 100.0, 0.0}, "shot noise");
  // Read noise above the shot noise, and a gain of 4: mean 4 * 0.2 * 50 = 40, variance
  // 16 * (100 + 400) / 100 = 80.
  expect_model_moments({{0.2, 10.0, 20.0, 4.0}, 50.0, 0.0}, "read noise and gain");
  // The --noise Gaussian adds its variance after the gain.
  expect_model_moments({{0.3, 5.0, 3.0, 1.0}, 120.0, 2.0}, "with --noise 2");
}

TEST(PhotonTransfer, ShotNoiseVarianceFallsAsElectronsPerLevelRise) {
  // Twice the electrons per grey level: half the shot-noise variance in grey levels, a
  // difference far outside the tolerance of the check above.
  PatchCase truth{{0.5, 2.5, 0.0, 1.0}, 100.0, 0.0};
  const Moments m = patch_moments(truth, 11);
  PatchCase wrong = truth;
  wrong.model.electrons_per_level = 5.0;
  const Moments w = patch_moments(wrong, 11);
  EXPECT_GT(m.mean_square, 1.6 * w.mean_square);
  EXPECT_NEAR(w.mean_square, 10.0 + 1.0 / 12.0, 0.5);
}

TEST(PhotonTransfer, SampleIsAPureFunctionOfItsKey) {
  const PhotonTransfer model{0.3, 4.0, 2.0, 1.0};
  EXPECT_EQ(sample_grey(model, 80.0f, 12345), sample_grey(model, 80.0f, 12345));
  int differing = 0;
  for (std::uint64_t key = 0; key < 100; ++key)
    differing += sample_grey(model, 80.0f, key) != sample_grey(model, 80.0f, key + 1000);
  EXPECT_GT(differing, 90);
  // No light, no read noise: nothing but zero electrons.
  EXPECT_EQ(sample_grey({0.3, 4.0, 0.0, 1.0}, 0.0f, 7), 0.0f);
}

// With full light, 1 electron per level, no read noise and gain 1, a sample is the Poisson
// count itself.
double poisson_sample(double mean, std::uint64_t key) {
  return sample_grey({1.0, 1.0, 0.0, 1.0}, static_cast<float>(mean), key);
}

TEST(PhotonTransfer, ShotNoiseIsPoissonOnBothSidesOfTheSamplersSwitch) {
  // The sampler changes method at a mean of 10 (photon_transfer.cpp); below, at and above it,
  // and far above, the counts have the Poisson's mean and variance (both = the mean).
  constexpr int n = 200000;
  for (double mean : {0.7, 4.0, 9.9, 10.0, 30.0, 500.0, 20000.0}) {
    double sum = 0.0, square = 0.0;
    for (int i = 0; i < n; ++i) {
      const double k = poisson_sample(mean, 1000003ULL * static_cast<std::uint64_t>(i) + 17);
      ASSERT_EQ(k, std::floor(k));
      sum += k;
      square += k * k;
    }
    const double sample_mean = sum / n;
    const double sample_variance = (square - n * sample_mean * sample_mean) / (n - 1);
    // Standard errors: sqrt(mean / n) of the mean, sqrt((mean + 2 mean^2) / n) of the variance.
    EXPECT_NEAR(sample_mean, mean, 5.0 * std::sqrt(mean / n)) << mean;
    EXPECT_NEAR(sample_variance, mean, 5.0 * std::sqrt((mean + 2.0 * mean * mean) / n)) << mean;
  }
}

TEST(PhotonTransfer, ShotNoiseCountsFollowThePoissonProbabilities) {
  // Pearson's chi-square of the counts' histogram against the Poisson probabilities, bins with
  // an expected count >= 20, the tails lumped into the outer bins. The bound is the chi-square
  // quantile at p = 1e-4 (Wilson-Hilferty), so a correct sampler fails 1 in 10,000 seeds
  // and these are fixed.
  constexpr int n = 200000;
  for (double mean : {3.0, 9.0, 12.0, 40.0}) {
    std::vector<double> observed(400, 0.0);
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(
          poisson_sample(mean, 7919ULL * static_cast<std::uint64_t>(i) + 5));
      observed[std::min<std::size_t>(k, observed.size() - 1)] += 1.0;
    }
    std::vector<double> pmf(observed.size());
    pmf[0] = std::exp(-mean);
    for (std::size_t k = 1; k < pmf.size(); ++k)
      pmf[k] = pmf[k - 1] * mean / static_cast<double>(k);
    // Lump neighbouring counts into bins of expected >= 20; the last bin takes the tail.
    double chi2 = 0.0;
    int bins = 0;
    double expected = 0.0, seen = 0.0, tail = 1.0;
    for (std::size_t k = 0; k < pmf.size(); ++k) {
      expected += n * pmf[k];
      seen += observed[k];
      tail -= pmf[k];
      if (expected >= 20.0 && n * tail >= 20.0) {
        chi2 += (seen - expected) * (seen - expected) / expected;
        ++bins;
        expected = seen = 0.0;
      }
    }
    expected = std::max(expected, 1e-9);
    chi2 += (seen - expected) * (seen - expected) / expected;
    ++bins;
    const double df = bins - 1;
    const double z = 3.719;  // upper 1e-4 quantile of the standard normal
    const double bound = df * std::pow(1.0 - 2.0 / (9.0 * df) + z * std::sqrt(2.0 / (9.0 * df)), 3);
    EXPECT_LT(chi2, bound) << "mean " << mean << ", " << bins << " bins";
    EXPECT_GE(bins, 8) << mean;
  }
}

std::string file_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(PhotonTransfer, SequenceIsSeededAndTheSameForAnyThreadCount) {
  TempFolder a("ll-a");
  TempFolder b("ll-b");
  TempFolder c("ll-c");
  TempFolder clean("ll-clean");
  SynthOptions options;
  options.preset = "small";
  options.frames = 2;
  options.seed = 5;
  generate_sequence(options, clean.path());
  options.photon_transfer = PhotonTransfer{0.35, 8.0, 3.0, 1.0};
  generate_sequence(options, a.path());
  options.threads = 2;
  generate_sequence(options, b.path());
  for (const char* file : {"image_0/000000.png", "image_1/000001.png"})
    EXPECT_EQ(file_bytes(a.path() / file), file_bytes(b.path() / file)) << file;
  const std::string dark = file_bytes(a.path() / "image_0/000001.png");
  EXPECT_NE(dark, file_bytes(clean.path() / "image_0/000001.png"));
  // The left and right images, and two frames, get independent noise.
  EXPECT_NE(file_bytes(a.path() / "image_0/000000.png"), dark);
  EXPECT_NE(file_bytes(a.path() / "image_1/000001.png"), dark);
  EXPECT_NE(file_bytes(a.path() / "synth.yaml").find("light: 0.34999999999999998"),
            std::string::npos);
  // Another seed: other noise (and another street).
  options.seed = 6;
  generate_sequence(options, c.path());
  EXPECT_NE(file_bytes(c.path() / "image_0/000001.png"), dark);
}

std::string error_of(const PhotonTransfer& model) {
  try {
    validate(model);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PhotonTransfer, UnusableValuesAreRefusedNamingTheOption) {
  const PhotonTransfer good{0.35, 20.0, 3.0, 1.0};
  EXPECT_EQ(error_of(good), "");
  EXPECT_EQ(error_of({1.0, 20.0, 0.0, 1.0}), "");  // full light, no read noise: allowed
  for (double light : {0.0, -0.2, 1.01, std::numeric_limits<double>::quiet_NaN()}) {
    PhotonTransfer bad = good;
    bad.light = light;
    EXPECT_NE(error_of(bad).find("--light"), std::string::npos) << light;
  }
  PhotonTransfer bad = good;
  bad.read_noise = -1.0;
  EXPECT_NE(error_of(bad).find("--read-noise"), std::string::npos);
  bad = good;
  bad.electrons_per_level = 0.0;
  EXPECT_NE(error_of(bad).find("--electrons-per-level"), std::string::npos);
  bad = good;
  bad.gain = 0.0;
  EXPECT_NE(error_of(bad).find("--gain"), std::string::npos);
  bad = good;
  bad.gain = std::numeric_limits<double>::infinity();
  EXPECT_NE(error_of(bad).find("--gain"), std::string::npos);
  // generate_sequence checks them too, before writing anything.
  TempFolder dir("ll-bad");
  SynthOptions options;
  options.preset = "small";
  options.frames = 1;
  options.photon_transfer = PhotonTransfer{1.5, 20.0, 3.0, 1.0};
  EXPECT_THROW(generate_sequence(options, dir.path() / "out"), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out"));
}

}  // namespace
}  // namespace slamtune::synth
