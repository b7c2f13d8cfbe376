#pragma once
// Tree-structured Parzen Estimator (Bergstra, Bardenet, Bengio, Kegl, NIPS 2011).
// After n_startup random trials, the told trials are split: the best
// n_good = min(ceil(gamma * n), max_good) successes are "good", every other trial - the rest of
// the successes and every failure - is "bad". Per parameter, l(x) is a Parzen estimator of the
// good values and g(x) of the bad ones (numeric: truncated Gaussians in unit space, log space for
// log-scaled parameters; bool/categorical: smoothed counts). n_candidates configs are drawn from
// l and the one maximising l(x)/g(x) (the expected-improvement criterion of the paper) is asked.
//
// Failures: a region where runs fail fills g and never l, so TPE moves away from it.
// Parallel asks: with constant_liar, asked but untold trials count as bad, so a batch spreads
// out instead of proposing the same point n times (sequential use is unaffected).
// Speed: the bad group's per-parameter counts are kept in bins as trials arrive, so an ask costs
// O(n_candidates * bins-in-reach) rather than O(history): see parzen.hpp.

#include <set>
#include <span>

#include "core/random.hpp"
#include "optim/optimizer.hpp"

namespace slamtune::optim {

struct TpeOptions {
  std::size_t n_startup = 10;     // random trials first
  double gamma = 0.15;            // fraction of told trials that are "good"
  std::size_t max_good = 25;      // cap on the good group (keeps l(x) sharp for long studies)
  std::size_t n_candidates = 24;  // draws from l(x) per ask
  double prior_weight = 1.0;      // weight of the uniform prior in every estimator
  bool constant_liar = true;
  std::size_t bins = 256;         // bins of the binned estimator
  std::size_t exact_limit = 256;  // groups larger than this use the binned estimator
};

// The TPE model over a space, usable by any optimiser: feed it observations, ask it for a config.
class TpeModel {
 public:
  TpeModel(const SearchSpace& space, TpeOptions options);

  // Adds a config to the bad-or-good pool. `value` is nullopt for failures and for pending
  // (constant-liar) trials, which only ever count as bad.
  void add(TrialId id, const Config& config);
  void set_value(TrialId id, std::optional<double> value);
  std::size_t observations() const { return told_; }
  std::size_t successes() const { return ranked_.size(); }
  // The config maximising l/g among n_candidates draws from l; nullopt without any success.
  std::optional<Config> suggest(Rng& rng) const;
  // The same with the good group given (pooled trial ids, best first) and every other pooled
  // config bad: MO-TPE ranks by non-domination and passes its own. nullopt for an empty group.
  std::optional<Config> suggest_given(std::span<const TrialId> good, Rng& rng) const;

 private:
  struct Encoded {
    std::vector<double> unit;           // numeric parameters, in [0, 1]
    std::vector<std::size_t> category;  // categorical/bool parameters, index of the value
  };
  Encoded encode(const Config& config) const;
  std::size_t bin_of(double unit) const;

  const SearchSpace& space_;
  TpeOptions options_;
  std::vector<std::size_t> numeric_;      // indices of numeric parameters
  std::vector<std::size_t> categorical_;  // indices of categorical/bool parameters
  std::vector<Encoded> encoded_;          // by trial id (ids are dense)
  std::vector<bool> present_;
  std::set<std::pair<double, TrialId>> ranked_;  // told successes, best first
  std::size_t told_ = 0;
  std::size_t pool_ = 0;  // configs in the histograms below
  // All pooled configs, per parameter: bin counts, sums for the standard deviation.
  std::vector<std::vector<double>> bin_counts_;
  std::vector<double> sum_;
  std::vector<double> sum_sq_;
  std::vector<std::vector<double>> category_counts_;
};

class Tpe final : public Optimizer {
 public:
  Tpe(SearchSpace space, TpeOptions options, std::uint64_t seed);

  std::string_view kind() const override { return "tpe"; }
  bool search_finished() const override { return false; }

 private:
  std::vector<Proposal> propose(std::size_t n, TrialId first_id) override;
  void observe(const TrialRecord& record) override;

  TpeOptions options_;
  Rng rng_;
  TpeModel model_;
};

}  // namespace slamtune::optim
