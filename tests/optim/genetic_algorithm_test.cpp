// The thesis GA (3.4.3): selection, pairing, crossover, mutation counts, elitism, convergence.
#include "optim/genetic_algorithm.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <set>

namespace slamtune::optim {
namespace {

// Five parameters by the thesis rule, like the thesis's five ORB-SLAM2 parameters.
SearchSpace thesis_space() {
  return SearchSpace(
      {Parameter::thesis("iniThFAST", ParamType::kInt, ParamValue{std::int64_t{12}}),
       Parameter::thesis("nLevels", ParamType::kInt, ParamValue{std::int64_t{8}}),
       Parameter::thesis("Iterations", ParamType::kInt, ParamValue{std::int64_t{20}}),
       Parameter::thesis("minParallax", ParamType::kFloat, ParamValue{1.0}),
       Parameter::thesis("minObservations", ParamType::kInt, ParamValue{std::int64_t{3}})});
}

// A known function: squared distance (in unit space) to a fixed point.
const std::vector<double> kTarget = {0.3, 0.7, 0.1, 0.85, 0.5};

double sphere(const SearchSpace& space, const Config& c) {
  double sum = 0.0;
  for (std::size_t i = 0; i < space.size(); ++i) {
    const auto& p = space.parameters()[i];
    const double d = p.to_unit(c.at(p.name())) - kTarget[i];
    sum += d * d;
  }
  return sum;
}

// Runs one generation: ask until the barrier, tell everything; `fail` decides failures.
std::size_t run_generation(GeneticAlgorithm& ga, const std::function<bool(const Config&)>& fail) {
  std::size_t asked = 0;
  const std::size_t done = ga.generations().size();
  while (ga.generations().size() == done) {
    const auto batch = ga.ask(7);
    if (batch.empty()) break;
    asked += batch.size();
    for (const auto& r : batch) {
      ga.tell(r.id, fail(r.config) ? Outcome::failure("lost")
                                   : Outcome::success(sphere(ga.space(), r.config)));
    }
  }
  return asked;
}

TEST(GeneticAlgorithm, SelectionPairingCrossoverAndMutationAsTheThesis) {
  GeneticOptions o;
  o.population = 20;
  o.generations = 3;
  GeneticAlgorithm ga(thesis_space(), o, 42);
  // Failures where minObservations is at its largest value: they must rank last.
  const auto fails = [](const Config& c) {
    return std::get<std::int64_t>(c.at("minObservations")) == 6;
  };

  // Generation 0: 20 random individuals; the barrier holds the rest back until all are told.
  const auto first = ga.ask(100);
  ASSERT_EQ(first.size(), 20u);
  EXPECT_TRUE(ga.ask(5).empty());
  for (const auto& r : first) {
    ga.tell(r.id,
            fails(r.config) ? Outcome::failure() : Outcome::success(sphere(ga.space(), r.config)));
  }
  ASSERT_EQ(ga.generations().size(), 1u);
  const auto g0 = ga.generations()[0];  // a copy: later generations reallocate the list
  ASSERT_EQ(g0.ranked.size(), 20u);
  for (std::size_t i = 1; i < g0.ranked.size(); ++i) {
    const auto& a = *g0.ranked[i - 1].outcome;
    const auto& b = *g0.ranked[i].outcome;
    EXPECT_TRUE(!b.ok() || (a.ok() && a.value() <= b.value())) << "not sorted, failures not last";
  }
  ASSERT_LE(g0.failures, 10u);  // enough successes to fill the parents with them

  // Generation 1: all 20 re-run (the thesis's 200 x 15 runs count parents again).
  EXPECT_EQ(run_generation(ga, fails), 20u);
  ASSERT_EQ(ga.generations().size(), 2u);
  const auto g1 = ga.generations()[1];
  std::size_t parents = 0;
  std::size_t children = 0;
  std::size_t mutated = 0;
  std::set<int> parent_ranks;
  std::map<std::pair<int, int>, int> children_of_pair;
  const auto& params = ga.space().parameters();
  for (const auto& ind : g1.ranked) {
    mutated += ind.mutated;
    // Genes that differ from the expected source, to be explained by the one mutation.
    std::size_t unexplained = 0;
    if (ind.origin == GeneticAlgorithm::Origin::kParent) {
      ++parents;
      parent_ranks.insert(ind.parent_a);
      const auto& source = g0.ranked[static_cast<std::size_t>(ind.parent_a)].config;
      for (const auto& p : params) unexplained += ind.config.at(p.name()) != source.at(p.name());
    } else {
      ASSERT_EQ(ind.origin, GeneticAlgorithm::Origin::kChild);
      ++children;
      // Fittest pairing: ranks 2k and 2k+1.
      const int lo = std::min(ind.parent_a, ind.parent_b);
      const int hi = std::max(ind.parent_a, ind.parent_b);
      EXPECT_EQ(lo % 2, 0);
      EXPECT_EQ(hi, lo + 1);
      ++children_of_pair[{lo, hi}];
      // Two-point crossover: genes [cut_begin, cut_end) from parent_b, the rest from parent_a.
      EXPECT_GE(ind.cut_begin, 0);
      EXPECT_LT(ind.cut_begin, ind.cut_end);
      EXPECT_LE(ind.cut_end, static_cast<int>(params.size()));
      EXPECT_FALSE(ind.cut_begin == 0 && ind.cut_end == static_cast<int>(params.size()));
      const auto& pa = g0.ranked[static_cast<std::size_t>(ind.parent_a)].config;
      const auto& pb = g0.ranked[static_cast<std::size_t>(ind.parent_b)].config;
      for (std::size_t g = 0; g < params.size(); ++g) {
        const bool from_b =
            static_cast<int>(g) >= ind.cut_begin && static_cast<int>(g) < ind.cut_end;
        const auto& name = params[g].name();
        unexplained += ind.config.at(name) != (from_b ? pb : pa).at(name);
      }
    }
    if (ind.mutated) {
      EXPECT_LE(unexplained, 1u) << "a mutation re-draws exactly one gene";
    } else {
      EXPECT_EQ(unexplained, 0u);
    }
  }
  EXPECT_EQ(parents, 10u);
  EXPECT_EQ(children, 10u);
  EXPECT_EQ(mutated, 2u);  // 10 % of 20
  // Fittest half: exactly ranks 0..9 of generation 0 survive.
  EXPECT_EQ(parent_ranks, (std::set<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(children_of_pair.size(), 5u);
  for (const auto& [pair, count] : children_of_pair) EXPECT_EQ(count, 2) << pair.first;
  // Elitism: an unmutated parent keeps its (noise-free) value, so the best cannot get worse
  // unless the best was mutated.
  EXPECT_LE(g1.best()->outcome->value(), g0.best()->outcome->value() + 1e-12);

  EXPECT_EQ(run_generation(ga, fails), 20u);
  EXPECT_TRUE(ga.finished());
  EXPECT_EQ(ga.trials().size(), 60u);
  EXPECT_TRUE(ga.ask(1).empty());
}

TEST(GeneticAlgorithm, WithoutReevaluationOnlyChildrenRun) {
  GeneticOptions o;
  o.population = 40;
  o.generations = 4;
  o.reevaluate_parents = false;
  GeneticAlgorithm ga(thesis_space(), o, 3);
  const auto never = [](const Config&) { return false; };
  EXPECT_EQ(run_generation(ga, never), 40u);
  for (int g = 1; g < 4; ++g) EXPECT_EQ(run_generation(ga, never), 20u);
  EXPECT_TRUE(ga.finished());
  // (mu + lambda): the best value never gets worse from one generation to the next.
  for (std::size_t g = 1; g < ga.generations().size(); ++g) {
    EXPECT_LE(ga.generations()[g].best()->outcome->value(),
              ga.generations()[g - 1].best()->outcome->value());
    std::size_t mutated = 0;
    for (const auto& ind : ga.generations()[g].ranked) {
      mutated += ind.mutated;
      if (ind.mutated) {
        EXPECT_EQ(ind.origin, GeneticAlgorithm::Origin::kChild);
      }
    }
    EXPECT_EQ(mutated, 4u);
  }
}

TEST(GeneticAlgorithm, ConvergesOnAKnownFunction) {
  GeneticOptions o;
  o.population = 40;
  o.generations = 15;
  GeneticAlgorithm ga(thesis_space(), o, 2024);
  const auto never = [](const Config&) { return false; };
  while (!ga.finished()) run_generation(ga, never);
  const auto& gens = ga.generations();
  ASSERT_EQ(gens.size(), 15u);
  // The function is separable, so its minimum over the grid is the sum of per-gene minima.
  double optimum = 0.0;
  for (std::size_t i = 0; i < ga.space().size(); ++i) {
    const auto& p = ga.space().parameters()[i];
    double best_gene = 1e9;
    for (const auto& v : p.values()) {
      const double d = p.to_unit(v) - kTarget[i];
      best_gene = std::min(best_gene, d * d);
    }
    optimum += best_gene;
  }
  const double first = gens.front().best()->outcome->value() - optimum;
  const double last = gens.back().best()->outcome->value() - optimum;
  // 600 evaluations of a 4-million-point grid: within a small fraction of the start's regret.
  EXPECT_LT(last, first / 20) << "first generation regret " << first << ", last " << last;
  // The population converges, not only its best: the median halves at least twice.
  const auto median = [](const GeneticAlgorithm::Generation& g) {
    return g.ranked[g.ranked.size() / 2].outcome->value();
  };
  EXPECT_LT(median(gens.back()), median(gens.front()) / 4);
}

TEST(GeneticAlgorithm, RejectsAPopulationThatCannotPairUp) {
  GeneticOptions o;
  o.population = 30;
  EXPECT_THROW(GeneticAlgorithm(thesis_space(), o, 1), std::invalid_argument);
}

}  // namespace
}  // namespace slamtune::optim
