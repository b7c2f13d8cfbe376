#pragma once
// NSGA-II (Deb, Pratap, Agarwal, Meyarivan, IEEE TEC 2002): the thesis GA's multi-objective
// form. Where the thesis GA ranks a generation by one value and keeps the fittest half, NSGA-II
// ranks by non-domination (with constraint domination, then failures last) and, inside the
// front that does not fit, by crowding distance, so the survivors spread along the front.
//   1. generation 0: `population` random configs, each evaluated;
//   2. parents: the survivors (generation 0 itself at first), each with its rank and crowding;
//   3. offspring: `population` children, in pairs, each parent picked by a binary tournament
//      (lower rank, then larger crowding distance, then the earlier trial);
//   4. crossover with probability crossover_probability: numeric parameters by simulated binary
//      crossover (SBX, index crossover_eta) in the parameter's unit space, each with
//      probability 1/2, then snapped to a valid value; categorical and boolean ones swapped
//      with probability 1/2;
//   5. mutation of each gene with probability mutation_probability (0: 1 / genes): numeric by
//      polynomial mutation (index mutation_eta) in unit space, categorical/boolean re-drawn
//      among the other values;
//   6. evaluate the children, sort parents + children together, keep the best `population`
//      as survivors, repeat from 3 until `generations` generations (generation 0 included) are
//      evaluated.
// Elitism comes from step 6. Parents keep their values (NSGA-II's form; a noisy objective's
// lucky value can therefore persist, which the method layer's re-tests check).

#include "core/random.hpp"
#include "optim/optimizer.hpp"
#include "optim/pareto.hpp"

namespace slamtune::optim {

struct Nsga2Options {
  std::size_t population = 200;  // even (children come in pairs), at least 4
  std::size_t generations = 15;  // generation 0 (random) counts as the first
  double crossover_probability = 0.9;
  double crossover_eta = 20.0;
  double mutation_probability = 0.0;  // per gene; 0 = 1 / number of parameters
  double mutation_eta = 20.0;
};

class Nsga2 final : public Optimizer {
 public:
  struct Individual {
    Config config;
    TrialId trial = 0;
    std::optional<Outcome> outcome;  // set once told
    std::size_t rank = 0;            // among the survivors: front index, failures after all
    double crowding = 0.0;
  };

  Nsga2(SearchSpace space, Nsga2Options options, std::uint64_t seed);

  std::string_view kind() const override { return "nsga2"; }
  bool multi_objective() const override { return true; }
  bool search_finished() const override { return evaluated_generations_ >= options_.generations; }
  const Nsga2Options& options() const { return options_; }
  // The current survivors (parents of the next generation), ranked: empty until generation 0
  // is evaluated.
  const std::vector<Individual>& survivors() const { return survivors_; }
  std::size_t evaluated_generations() const { return evaluated_generations_; }

 private:
  std::vector<Proposal> propose(std::size_t n, TrialId first_id) override;
  void observe(const TrialRecord& record) override;
  void complete_generation();
  void breed();
  const Individual& tournament();
  void crossover(Config& a, Config& b);
  void mutate(Config& c);

  Nsga2Options options_;
  Rng rng_;
  std::vector<Individual> offspring_;  // the generation being evaluated
  std::size_t next_to_ask_ = 0;
  std::size_t awaiting_ = 0;
  std::vector<Individual> survivors_;
  std::size_t evaluated_generations_ = 0;
};

// Ranks individuals in place as NSGA-II's survival does and returns the order, best first:
// successes by constrained non-domination front, then by crowding distance (larger first) and
// trial id; failures after every success, by trial id. Sets rank and crowding of each.
std::vector<std::size_t> nsga2_order(std::vector<Nsga2::Individual>& individuals);

}  // namespace slamtune::optim
