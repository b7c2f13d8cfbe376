#pragma once
// Standard test functions for optimisers, with their search spaces and optional noise, used by
// the optimiser tests and bench/optim_anytime.cpp. Cheap to evaluate, so a comparison over many
// seeds measures the optimiser, not the objective.
//   Branin (2-d, x1 in [-5, 10], x2 in [0, 15]): minimum 0.397887 at three points.
//   Hartmann-6 (6-d, [0, 1]^6): minimum -3.32237.

#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/random.hpp"
#include "core/search_space.hpp"

namespace slamtune::optim {

struct BenchmarkFunction {
  std::string name;
  SearchSpace space;
  double minimum = 0.0;
  double (*evaluate)(const Config&) = nullptr;  // noise-free value
};

BenchmarkFunction branin();
BenchmarkFunction hartmann6();

double branin_value(double x1, double x2);
double hartmann6_value(const double (&x)[6]);

// One noisy run: value + N(0, noise_sd).
double noisy_run(const BenchmarkFunction& f, const Config& config, double noise_sd, Rng& rng);

class Optimizer;

// A study on a benchmark function: ask `batch` at a time, evaluate each request as the mean of
// fidelity.repeats noisy runs, tell, until `max_runs` runs are spent or the optimiser finishes.
// A run over a fraction q of the frames costs q runs and has noise noise_sd / sqrt(q) (the
// synthetic analogue of an ATE over a prefix of the sequence).
// After every told trial the curve gets a point: runs so far and the true (noise-free) value
// of the optimiser's incumbent() (its lowest mean; best() until a full-fidelity success),
// which is what the study would hand to the user.
struct AnytimePoint {
  double runs = 0.0;  // repeats * frames_fraction summed
  double incumbent_true = 0.0;
  double incumbent_observed = 0.0;
  // The lowest true value of any config evaluated so far (at any fidelity): how good the
  // configs found are, apart from the noise in picking one of them.
  double best_evaluated_true = 0.0;
  // The same over configs evaluated at the full fidelity (frames_fraction 1; the whole
  // sequence): a config only glimpsed on a prefix does not count.
  double best_full_true = 0.0;
};
std::vector<AnytimePoint> run_benchmark(Optimizer& optimizer, const BenchmarkFunction& f,
                                        double noise_sd, double max_runs, std::uint64_t noise_seed,
                                        std::size_t batch = 1);
// The incumbent's true value once `runs` runs were spent (the last point at or before it).
double incumbent_at(const std::vector<AnytimePoint>& curve, double runs);
// best_evaluated_true / best_full_true at `runs` runs.
double best_evaluated_at(const std::vector<AnytimePoint>& curve, double runs);
double best_full_at(const std::vector<AnytimePoint>& curve, double runs);

}  // namespace slamtune::optim
