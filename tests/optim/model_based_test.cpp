// TPE and BOHB against random search on noisy Branin and Hartmann-6, over many seeds. The
// margin required is far beyond the seed-to-seed spread (one-sided Welch test at p < 1e-3 and a
// mean gap of more than 3 standard errors), so the test cannot pass by luck.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

#include "core/significance.hpp"
#include "core/statistics.hpp"
#include "optim/benchmark_functions.hpp"
#include "optim/bohb.hpp"
#include "optim/random_search.hpp"
#include "optim/tpe.hpp"

namespace slamtune::optim {
namespace {

using Factory = std::function<std::unique_ptr<Optimizer>(const SearchSpace&, std::uint64_t)>;

// Simple regret (true value minus the function's minimum) of the best config evaluated on the
// whole sequence (frames_fraction 1) after `runs` runs, one value per seed. Picking among the
// configs found, under noise, is the job of the method layer's re-tests; this measures how good
// the configs are that the optimiser finds and fully evaluates.
std::vector<double> regrets(const BenchmarkFunction& f, const Factory& make, double noise,
                            double runs, int seeds) {
  std::vector<double> out;
  for (int s = 0; s < seeds; ++s) {
    auto optimizer = make(f.space, 1000 + static_cast<std::uint64_t>(s));
    const auto curve =
        run_benchmark(*optimizer, f, noise, runs, 77 + static_cast<std::uint64_t>(s));
    out.push_back(best_full_at(curve, runs) - f.minimum);
  }
  return out;
}

void expect_clearly_better(const std::vector<double>& model, const std::vector<double>& random,
                           const std::string& what) {
  const auto welch = welch_t_test(model, random);
  const auto n_model = static_cast<double>(model.size());
  const auto n_random = static_cast<double>(random.size());
  const double se = std::sqrt(std_sample(model) * std_sample(model) / n_model +
                              std_sample(random) * std_sample(random) / n_random);
  const double gap = mean(random) - mean(model);
  std::printf("%-22s model %.4f +- %.4f  random %.4f +- %.4f  gap/se %.1f  p %.2g\n", what.c_str(),
              mean(model), std_sample(model), mean(random), std_sample(random), gap / se,
              welch.p_value);
  EXPECT_GT(gap, 3.0 * se) << what;
  EXPECT_LT(welch.p_value / 2, 1e-3) << what;  // one-sided
}

const Factory kRandom = [](const SearchSpace& space, std::uint64_t seed) {
  return std::make_unique<RandomSearch>(space, seed);
};
const Factory kTpe = [](const SearchSpace& space, std::uint64_t seed) {
  return std::make_unique<Tpe>(space, TpeOptions{}, seed);
};
// BOHB on the frames resource: a run over a fraction q of the frames costs q runs and is
// noisier by 1/sqrt(q) (run_benchmark), the synthetic analogue of an ATE over a prefix.
const Factory kBohb = [](const SearchSpace& space, std::uint64_t seed) {
  BohbOptions o;
  o.hyperband.max_resource = 27;
  o.hyperband.resource = ResourceKind::kFrames;
  o.hyperband.iterations = 0;
  return std::make_unique<Bohb>(space, o, seed);
};

// Noise sd 1 on Branin (values 0.4..300; its near-optimal basin spans about 0.4..3) and 0.3 on
// Hartmann-6 (a tenth of its range): a single run misranks close configs, yet there is
// something to learn.
constexpr double kBraninNoise = 1.0;
constexpr double kHartmannNoise = 0.3;
constexpr int kSeeds = 24;

TEST(ModelBased, TpeBeatsRandomOnNoisyBranin) {
  const auto f = branin();
  expect_clearly_better(regrets(f, kTpe, kBraninNoise, 100, kSeeds),
                        regrets(f, kRandom, kBraninNoise, 100, kSeeds), "TPE branin");
}

TEST(ModelBased, TpeBeatsRandomOnNoisyHartmann6) {
  const auto f = hartmann6();
  expect_clearly_better(regrets(f, kTpe, kHartmannNoise, 150, kSeeds),
                        regrets(f, kRandom, kHartmannNoise, 150, kSeeds), "TPE hartmann6");
}

// Compared at equal cost in runs, not trials: BOHB's first rungs cost 1/27 of a run each.
TEST(ModelBased, BohbBeatsRandomOnNoisyBranin) {
  const auto f = branin();
  expect_clearly_better(regrets(f, kBohb, kBraninNoise, 200, kSeeds),
                        regrets(f, kRandom, kBraninNoise, 200, kSeeds), "BOHB branin");
}

TEST(ModelBased, BohbBeatsRandomOnNoisyHartmann6) {
  const auto f = hartmann6();
  expect_clearly_better(regrets(f, kBohb, kHartmannNoise, 200, kSeeds),
                        regrets(f, kRandom, kHartmannNoise, 200, kSeeds), "BOHB hartmann6");
}

}  // namespace
}  // namespace slamtune::optim
