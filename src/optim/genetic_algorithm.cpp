#include "optim/genetic_algorithm.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_set>

#include "core/random_draw.hpp"

namespace slamtune::optim {
namespace {

bool individual_ranks_before(const GeneticAlgorithm::Individual& a,
                             const GeneticAlgorithm::Individual& b) {
  const bool a_ok = a.outcome && a.outcome->ok();
  const bool b_ok = b.outcome && b.outcome->ok();
  if (a_ok != b_ok) return a_ok;  // failures rank last
  if (a_ok && a.outcome->value() != b.outcome->value()) {
    return a.outcome->value() < b.outcome->value();
  }
  return a.trial < b.trial;
}

}  // namespace

const GeneticAlgorithm::Individual* GeneticAlgorithm::Generation::best() const {
  if (ranked.empty() || !ranked.front().outcome || !ranked.front().outcome->ok()) return nullptr;
  return &ranked.front();
}

GeneticAlgorithm::GeneticAlgorithm(SearchSpace space, GeneticOptions options, std::uint64_t seed)
    : Optimizer(std::move(space)), options_(options), rng_(seed) {
  if (options_.population < 4 || options_.population % 4 != 0) {
    throw std::invalid_argument("GA population must be a multiple of 4 (at least 4), got " +
                                std::to_string(options_.population));
  }
  if (options_.generations < 1) throw std::invalid_argument("GA needs at least 1 generation");
  if (!(options_.mutation_rate >= 0.0 && options_.mutation_rate <= 1.0)) {
    throw std::invalid_argument("GA mutation rate must be in [0, 1]");
  }
  // Generation 0: random individuals, distinct while the space allows it.
  std::unordered_set<std::string> seen;
  for (std::size_t i = 0; i < options_.population; ++i) {
    Config c = this->space().sample(rng_);
    for (int attempt = 0; attempt < 100 && seen.contains(config_key(c)); ++attempt) {
      c = this->space().sample(rng_);
    }
    seen.insert(config_key(c));
    Individual individual;
    individual.config = std::move(c);
    current_.push_back(std::move(individual));
    to_evaluate_.push_back(i);
  }
}

std::vector<Optimizer::Proposal> GeneticAlgorithm::propose(std::size_t n, TrialId first_id) {
  std::vector<Proposal> proposals;
  while (proposals.size() < n && next_to_ask_ < to_evaluate_.size()) {
    auto& individual = current_[to_evaluate_[next_to_ask_++]];
    individual.trial = first_id + proposals.size();
    proposals.push_back(
        {individual.config, fixed_fidelity(), static_cast<int>(completed_.size()), -1});
    ++awaiting_;
  }
  return proposals;
}

void GeneticAlgorithm::observe(const TrialRecord& record) {
  auto it = std::find_if(current_.begin(), current_.end(), [&](const Individual& ind) {
    return ind.trial == record.request.id && !ind.outcome;
  });
  if (it == current_.end()) throw std::logic_error("GA told about a trial it did not ask");
  it->outcome = record.outcome;
  --awaiting_;
  if (awaiting_ == 0 && next_to_ask_ == to_evaluate_.size()) complete_generation();
}

void GeneticAlgorithm::complete_generation() {
  Generation g;
  g.index = completed_.size();
  g.evaluations = to_evaluate_.size();
  g.ranked = current_;
  std::stable_sort(g.ranked.begin(), g.ranked.end(), individual_ranks_before);
  g.failures = static_cast<std::size_t>(std::count_if(
      g.ranked.begin(), g.ranked.end(), [](const Individual& i) { return !i.outcome->ok(); }));
  completed_.push_back(std::move(g));
  if (!search_finished()) breed_next_generation();
}

void GeneticAlgorithm::breed_next_generation() {
  const auto& ranked = completed_.back().ranked;
  const std::size_t half = options_.population / 2;
  const auto& params = space().parameters();
  const std::size_t genes = params.size();

  std::vector<Individual> next;
  // Selection: the fittest half survives as parents.
  for (std::size_t r = 0; r < half; ++r) {
    Individual parent = ranked[r];
    parent.origin = Origin::kParent;
    parent.parent_a = static_cast<int>(r);
    parent.parent_b = -1;
    parent.cut_begin = parent.cut_end = -1;
    parent.mutated = false;
    parent.mutated_gene.clear();
    if (options_.reevaluate_parents) {
      parent.trial.reset();
      parent.outcome.reset();
    }
    next.push_back(std::move(parent));
  }
  // Fittest pairing and two-point crossover: genes [a, b) swapped, with 0 <= a < b <= genes and
  // (a, b) != (0, genes) so that a child differs in the genes taken from each parent. One gene
  // leaves nothing to cross: the children are copies of their parents.
  for (std::size_t r = 0; r + 1 < half; r += 2) {
    const Config& pa = ranked[r].config;
    const Config& pb = ranked[r + 1].config;
    std::size_t a = 0;
    std::size_t b = genes;
    if (genes >= 2) {
      do {
        a = draw_index(rng_, genes + 1);
        b = draw_index(rng_, genes + 1);
        if (a > b) std::swap(a, b);
      } while (a == b || (a == 0 && b == genes));
    }
    const auto child = [&](const Config& from, std::size_t rank_a, std::size_t rank_b) {
      Individual c;
      c.config = from;
      c.origin = Origin::kChild;
      c.parent_a = static_cast<int>(rank_a);
      c.parent_b = static_cast<int>(rank_b);
      c.cut_begin = static_cast<int>(a);
      c.cut_end = static_cast<int>(b);
      return c;
    };
    Individual c1 = child(pa, r, r + 1);
    Individual c2 = child(pb, r + 1, r);
    for (std::size_t g = a; g < b && genes >= 2; ++g) {
      const auto& name = params[g].name();
      c1.config[name] = pb.at(name);
      c2.config[name] = pa.at(name);
    }
    next.push_back(std::move(c1));
    next.push_back(std::move(c2));
  }
  // Mutation: distinct individuals among those that will be evaluated, one gene re-drawn.
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < next.size(); ++i) {
    if (options_.reevaluate_parents || next[i].origin == Origin::kChild) candidates.push_back(i);
  }
  const auto wanted = static_cast<std::size_t>(
      std::llround(options_.mutation_rate * static_cast<double>(options_.population)));
  const std::size_t count = std::min(wanted, candidates.size());
  std::vector<std::size_t> mutable_genes;
  for (std::size_t g = 0; g < genes; ++g) {
    const auto card = params[g].cardinality();
    if (!card || *card > 1) mutable_genes.push_back(g);
  }
  for (std::size_t k = 0; k < count && !mutable_genes.empty(); ++k) {
    std::swap(candidates[k], candidates[k + draw_index(rng_, candidates.size() - k)]);
    auto& individual = next[candidates[k]];
    const auto& p = params[mutable_genes[draw_index(rng_, mutable_genes.size())]];
    const ParamValue old = individual.config.at(p.name());
    ParamValue fresh = old;
    if (p.is_discrete()) {
      // Uniform over the other values.
      const auto& values = p.values();
      const auto at = p.index_of(old);
      std::size_t i = draw_index(rng_, values.size() - (at ? 1 : 0));
      if (at && i >= *at) ++i;
      fresh = values[i];
    } else {
      for (int attempt = 0; attempt < 100 && fresh == old; ++attempt) fresh = p.sample(rng_);
    }
    individual.config[p.name()] = fresh;
    individual.mutated = true;
    individual.mutated_gene = p.name();
    if (individual.origin == Origin::kParent) {  // a changed parent is a new, unmeasured config
      individual.trial.reset();
      individual.outcome.reset();
    }
  }

  current_ = std::move(next);
  to_evaluate_.clear();
  for (std::size_t i = 0; i < current_.size(); ++i) {
    if (!current_[i].outcome) to_evaluate_.push_back(i);
  }
  next_to_ask_ = 0;
  awaiting_ = 0;
  if (to_evaluate_.empty()) complete_generation();  // nothing new to run (cannot happen > 0 kids)
}

}  // namespace slamtune::optim
