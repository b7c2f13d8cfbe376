#pragma once
// Hyperband (Li et al., JMLR 2018, Algorithm 1), the thesis's 3.4.4:
//   s_max = floor(log_eta R), B = (s_max + 1) R
//   for s = s_max .. 0:  n = ceil(B/R * eta^s / (s+1)),  r = R eta^-s
//     SuccessiveHalving: T = n new configs; for i = 0..s: n_i = floor(n eta^-i),
//     r_i = r eta^i, evaluate T at r_i, keep the best floor(n_i / eta).
// The resource r_i becomes a Fidelity: repeats averaged, a prefix of the frames, or both.
//
// Scheduling with parallel workers: the configs of a rung are asked as workers are free; a rung
// is promoted once all its outcomes are told. When every running bracket waits for outcomes, the
// next bracket starts, so workers stay busy; a caller that asks one at a time and tells before
// asking again sees exactly the paper's sequential order. Failed configs rank last and are never
// promoted (a rung may then hold fewer than the paper's count). New configs are drawn when they
// are asked, by random sampling here and by a model in BOHB (which derives from this class).

#include <deque>
#include <map>

#include "core/random.hpp"
#include "optim/optimizer.hpp"

namespace slamtune::optim {

enum class ResourceKind {
  kRepeats,  // r_i runs averaged (rounded, >= 1), whole sequence
  kFrames,   // one run over the first r_i / R of the frames
  kBoth,     // frames grow first (whole sequence at R / max_repeats), then repeats
};
std::string_view to_string(ResourceKind kind);
std::optional<ResourceKind> resource_kind_from_string(std::string_view text);

struct HyperbandOptions {
  double max_resource = 27.0;  // R: the resource of one full evaluation
  double eta = 3.0;            // the halving rate (> 1)
  ResourceKind resource = ResourceKind::kFrames;
  int max_repeats = 3;         // kBoth: repeats at the full resource R
  std::size_t iterations = 1;  // passes over all brackets; 0 = no end (the budget stops it)
};

struct Rung {
  std::size_t configs = 0;  // configs evaluated in this rung (n for i = 0, then the kept)
  double resource = 0.0;    // r_i = r eta^i
  std::size_t keep = 0;     // floor(n_i / eta), n_i = floor(n eta^-i): promoted (or, in the
                            // last rung, returned) configs
};
struct BracketPlan {
  int s = 0;
  std::vector<Rung> rungs;  // i = 0..s
};

// The brackets of one Hyperband iteration, s = s_max first (the paper's Table 1 for R = 81,
// eta = 3). Throws std::invalid_argument for R < 1 or eta <= 1.
std::vector<BracketPlan> hyperband_brackets(double max_resource, double eta);
// Evaluations of one iteration (sum of rung sizes), and its cost in units of R.
std::size_t hyperband_evaluations(const std::vector<BracketPlan>& brackets);
double hyperband_cost(const std::vector<BracketPlan>& brackets, double max_resource);

Fidelity fidelity_for(double resource, const HyperbandOptions& options);

class Hyperband : public Optimizer {
 public:
  Hyperband(SearchSpace space, HyperbandOptions options, std::uint64_t seed);

  std::string_view kind() const override { return "hyperband"; }
  bool search_finished() const override;
  const HyperbandOptions& options() const { return options_; }
  const std::vector<BracketPlan>& brackets() const { return plan_; }

 protected:
  // A new config for the first rung of a bracket whose first resource is `resource`.
  virtual Config new_config(double resource);
  // Called for every told trial, after the bracket bookkeeping.
  virtual void on_result(const TrialRecord& /*record*/) {}
  Rng& rng() { return rng_; }
  // Every rung runs the whole sequence or a prefix of it; only the whole measures the objective.
  double full_frames_fraction() const override { return 1.0; }
  // The top rung's repeats: only configs that got that far were fully evaluated.
  int full_evaluation_runs() const override {
    return fidelity_for(options_.max_resource, options_).repeats;
  }

 private:
  struct Bracket {
    std::size_t index = 0;  // global: iteration * (s_max + 1) + position
    const BracketPlan* plan = nullptr;
    std::size_t rung = 0;
    std::vector<Config> configs;  // of the current rung (rung 0: filled as asked)
    std::vector<TrialId> trials;  // parallel to configs, once asked
    std::size_t told = 0;
    std::size_t rung_size = 0;  // configs to evaluate in the current rung
  };

  std::vector<Proposal> propose(std::size_t n, TrialId first_id) override;
  void observe(const TrialRecord& record) override;
  bool start_next_bracket();
  void advance(Bracket& bracket);

  HyperbandOptions options_;
  Rng rng_;
  std::vector<BracketPlan> plan_;
  std::size_t started_ = 0;  // brackets started so far
  std::deque<Bracket> active_;
  std::map<TrialId, std::size_t> bracket_of_;  // outstanding trial -> Bracket::index
};

}  // namespace slamtune::optim
