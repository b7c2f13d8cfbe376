#pragma once
// BOHB (Falkner, Klein, Hutter, ICML 2018): Hyperband's brackets and successive halving, with
// the random sampling of new configs replaced by a TPE-style model:
// - a fraction random_fraction (rho, default 1/3) of new configs stays uniformly random;
// - otherwise the model is fitted on the highest fidelity that has N >= min_points + 2
//   observations (the paper's N_min + 2; min_points defaults to d + 1): the best
//   n_good = max(min_points, top_fraction * N) successes form l(x), the worst
//   n_bad = max(min_points, N - n_good) observations - failures rank last, so they are always
//   "bad" - form g(x) (the two overlap while N < 2 min_points, as in the paper), both
//   multivariate product-kernel KDEs (product_kde.hpp);
// - n_samples draws from l with bandwidths times bandwidth_factor; the one maximising
//   l(x) / g(x) is the new config.
//
// Observations are pooled by what they measure, the frames fraction, not by budget: with the
// repeats resource every rung estimates the same objective (only more precisely), so all
// configs feed one model, each through its most-repeated evaluation. Per budget, a study of a
// few dozen runs would fit its first model only near its end (R = 3, eta = 3, d = 5: three
// observations per budget every 12 runs). With the frames resource a prefix is another
// objective, so each budget keeps its own observations, as in the paper.
//
// The model learns from the search's own trials only. Confirming re-runs (confirm_runs) decide
// the incumbent but stay out: ranked among single runs, a config's mean over several runs loses
// to lucky single runs of worse configs, and the good group would drift towards luck. Kept out,
// the model learns as it would without confirmation (bench/optim.md, stvo, session 5).

#include <map>
#include <string>

#include "optim/hyperband.hpp"

namespace slamtune::optim {

struct BohbOptions {
  HyperbandOptions hyperband;
  double top_fraction = 0.15;
  double random_fraction = 1.0 / 3.0;
  std::size_t n_samples = 64;
  double bandwidth_factor = 3.0;
  // Falkner et al. use 1e-3. With it, once the good group fills with near-duplicates of one
  // config (a deterministic or low-noise objective), the bandwidths collapse onto it and BOHB
  // crawls: on Branin (noise sd 1, frames resource) its regret after 300 runs was 0.23 against
  // 0.008 with 0.1 (bench/optim.md). In unit space, 0.1 is two steps of a 21-value grid.
  double min_bandwidth = 0.1;
  std::size_t min_points = 0;  // 0: d + 1
  // Each KDE keeps at most this many points, taken evenly by rank from its group, so a model
  // costs O(max_kde_points) however long the study (the paper's BOHB keeps all).
  std::size_t max_kde_points = 256;
};

class Bohb final : public Hyperband {
 public:
  Bohb(SearchSpace space, BohbOptions options, std::uint64_t seed);

  std::string_view kind() const override { return "bohb"; }
  // New configs so far that came from the model (the rest were random), for reports and tests.
  std::size_t model_based() const { return model_based_; }
  // Observations behind the last model fitted (0 before the first), for tests and reports.
  std::size_t last_model_observations() const { return last_model_observations_; }

 private:
  Config new_config(double resource) override;
  void on_result(const TrialRecord& record) override;
  std::optional<Config> from_model();

  BohbOptions bohb_;
  std::size_t min_points_ = 0;
  // Frames fraction -> config key -> its told trial with the most repeats (latest on ties).
  std::map<double, std::map<std::string, TrialId>> observations_by_fidelity_;
  std::size_t model_based_ = 0;
  std::size_t last_model_observations_ = 0;
};

}  // namespace slamtune::optim
