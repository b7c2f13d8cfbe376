#pragma once
// The thesis's genetic algorithm (3.4.3, Algorithm 3), step by step:
//   1. generation 0: `population` random configs, each evaluated;
//   2. sort by value (failures last) and keep the fittest half as parents;
//   3. fittest pairing: parent 1 with 2, 3 with 4, ...;
//   4. two-point crossover: each pair gives two children (the genes between two cut points
//      swapped), so parents + children fill the population again;
//   5. mutation of round(mutation_rate * population) distinct individuals, one gene each,
//      re-drawn from that parameter's values (a value other than the current one);
//   6. evaluate and repeat from 2 until `generations` generations have been evaluated.
// Elitism: parents and children compete for the places, because step 2 ranks them together.
//
// The thesis counts 200 x 15 = 3,000 runs: every generation evaluates the whole population,
// parents included, so a parent's rank rests on a fresh run and a lucky run of a noisy SLAM
// system does not keep it alive forever (reevaluate_parents = true, the default). With
// reevaluate_parents = false parents keep their value and only children are run (mutation then
// touches children only, so every value belongs to the config it was measured on).

#include "core/random.hpp"
#include "optim/optimizer.hpp"

namespace slamtune::optim {

struct GeneticOptions {
  std::size_t population = 200;  // a multiple of 4 (halves pair up exactly)
  std::size_t generations = 15;  // generation 0 (random) counts as the first
  double mutation_rate = 0.1;    // of the population
  bool reevaluate_parents = true;
};

class GeneticAlgorithm final : public Optimizer {
 public:
  enum class Origin { kRandom, kParent, kChild };

  struct Individual {
    Config config;
    Origin origin = Origin::kRandom;
    // For a child: ranks (0-based) of its two parents in the previous generation; for a
    // parent: its own rank there. -1 otherwise.
    int parent_a = -1;
    int parent_b = -1;
    // Children: genes [cut_begin, cut_end) came from parent_b, the rest from parent_a.
    int cut_begin = -1;
    int cut_end = -1;
    bool mutated = false;
    std::string mutated_gene;
    // The trial that measured it (the parent's earlier trial when parents are not re-run).
    std::optional<TrialId> trial;
    std::optional<Outcome> outcome;
  };

  // One generation after its evaluation: members ranked best first.
  struct Generation {
    std::size_t index = 0;
    std::vector<Individual> ranked;
    std::size_t failures = 0;
    std::size_t evaluations = 0;  // trials run for this generation
    const Individual* best() const;
  };

  GeneticAlgorithm(SearchSpace space, GeneticOptions options, std::uint64_t seed);

  std::string_view kind() const override { return "ga"; }
  bool search_finished() const override { return completed_.size() >= options_.generations; }
  const GeneticOptions& options() const { return options_; }
  // Every fully evaluated generation, oldest first.
  const std::vector<Generation>& generations() const { return completed_; }

 private:
  std::vector<Proposal> propose(std::size_t n, TrialId first_id) override;
  void observe(const TrialRecord& record) override;
  // A generation is bred before any of it is asked: its members wait for no outcome.
  std::size_t search_proposals_independent_of_outcomes() const override {
    return to_evaluate_.size() - next_to_ask_;
  }
  void complete_generation();
  void breed_next_generation();

  GeneticOptions options_;
  Rng rng_;
  std::vector<Individual> current_;       // the generation being evaluated
  std::vector<std::size_t> to_evaluate_;  // indices into current_ still to ask
  std::size_t next_to_ask_ = 0;
  std::size_t awaiting_ = 0;
  std::vector<Generation> completed_;
};

}  // namespace slamtune::optim
