#pragma once
// Multi-objective TPE (Ozaki, Tanigaki, Watanabe, Onishi, "Multiobjective tree-structured
// Parzen estimator for computationally expensive optimization problems", GECCO 2020), in the
// form of Optuna's TPESampler with several objectives: TPE whose good group is chosen by
// non-domination rank instead of by value.
//
// The split, on every ask after n_startup random trials: n_good = min(ceil(gamma * told),
// max_good) as TPE's (gamma defaults to 0.10 here, Optuna's MOTPE default); the successes are
// sorted into fronts with constraint domination (optim/pareto.hpp), whole fronts fill the good
// group while they fit, and the front that does not fit is cut by greedy hypervolume subset
// selection against a reference just beyond that front's worst point (Optuna's rule). Every
// other trial - the rest of the successes, every failure, and with constant_liar every pending
// trial - is bad. The densities l(x) and g(x) and the candidate draw are TPE's own (TpeModel).
// Unlike Optuna, the good points are weighted equally (Optuna weights them by hypervolume
// contribution).

#include <vector>

#include "core/random.hpp"
#include "optim/pareto.hpp"
#include "optim/tpe.hpp"

namespace slamtune::optim {

// TPE's options with MO-TPE's default gamma.
TpeOptions motpe_default_options();

class MoTpe final : public Optimizer {
 public:
  MoTpe(SearchSpace space, TpeOptions options, std::uint64_t seed);

  std::string_view kind() const override { return "motpe"; }
  bool multi_objective() const override { return true; }
  bool search_finished() const override { return false; }
  // The good group the next model-based ask uses, by trial id (ascending).
  std::vector<TrialId> good_group();

 private:
  std::vector<Proposal> propose(std::size_t n, TrialId first_id) override;
  void observe(const TrialRecord& record) override;

  TpeOptions options_;
  Rng rng_;
  TpeModel model_;
  std::size_t told_ = 0;
  std::vector<TrialId> success_ids_;   // told successes, in trial order
  std::vector<Evaluation> successes_;  // their values and violations
  std::vector<TrialId> good_;          // as of the last tell
  bool good_stale_ = true;
};

}  // namespace slamtune::optim
