#include "optim/nsga2.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_set>

#include "core/random_draw.hpp"

namespace slamtune::optim {
namespace {

Nsga2::Individual individual_of(Config config) {
  Nsga2::Individual individual;
  individual.config = std::move(config);
  return individual;
}

}  // namespace

std::vector<std::size_t> nsga2_order(std::vector<Nsga2::Individual>& individuals) {
  std::vector<std::size_t> successes;
  std::vector<std::size_t> failures;
  std::vector<Evaluation> points;
  for (std::size_t i = 0; i < individuals.size(); ++i) {
    const auto& outcome = individuals[i].outcome;
    if (!outcome) throw std::logic_error("NSGA-II: ranking an individual not yet told");
    if (outcome->ok()) {
      successes.push_back(i);
      points.push_back({outcome->values(), outcome->violation()});
    } else {
      failures.push_back(i);
    }
  }
  std::vector<std::size_t> order;
  const auto fronts = non_dominated_fronts(points);
  for (std::size_t f = 0; f < fronts.size(); ++f) {
    const auto distances = crowding_distances(points, fronts[f]);
    std::vector<std::size_t> members;  // individuals' indices
    for (std::size_t m = 0; m < fronts[f].size(); ++m) {
      auto& individual = individuals[successes[fronts[f][m]]];
      individual.rank = f;
      individual.crowding = distances[m];
      members.push_back(successes[fronts[f][m]]);
    }
    std::stable_sort(members.begin(), members.end(), [&](std::size_t a, std::size_t b) {
      if (individuals[a].crowding != individuals[b].crowding) {
        return individuals[a].crowding > individuals[b].crowding;
      }
      return individuals[a].trial < individuals[b].trial;
    });
    order.insert(order.end(), members.begin(), members.end());
  }
  std::stable_sort(failures.begin(), failures.end(), [&](std::size_t a, std::size_t b) {
    return individuals[a].trial < individuals[b].trial;
  });
  for (const std::size_t i : failures) {
    individuals[i].rank = fronts.size();
    individuals[i].crowding = 0.0;
    order.push_back(i);
  }
  return order;
}

Nsga2::Nsga2(SearchSpace space, Nsga2Options options, std::uint64_t seed)
    : Optimizer(std::move(space)), options_(options), rng_(seed) {
  if (options_.population < 4 || options_.population % 2 != 0) {
    throw std::invalid_argument("NSGA-II population must be even and at least 4, got " +
                                std::to_string(options_.population));
  }
  if (options_.generations < 1) throw std::invalid_argument("NSGA-II needs at least 1 generation");
  if (!(options_.crossover_probability >= 0.0 && options_.crossover_probability <= 1.0)) {
    throw std::invalid_argument("NSGA-II crossover_probability must be in [0, 1]");
  }
  if (!(options_.mutation_probability >= 0.0 && options_.mutation_probability <= 1.0)) {
    throw std::invalid_argument("NSGA-II mutation_probability must be in [0, 1] (0: 1 / genes)");
  }
  if (!(options_.crossover_eta >= 0.0) || !(options_.mutation_eta >= 0.0)) {
    throw std::invalid_argument("NSGA-II crossover_eta and mutation_eta must be >= 0");
  }
  // Generation 0: random individuals, distinct while the space allows it.
  std::unordered_set<std::string> seen;
  for (std::size_t i = 0; i < options_.population; ++i) {
    Config c = this->space().sample(rng_);
    for (int attempt = 0; attempt < 100 && seen.contains(config_key(c)); ++attempt) {
      c = this->space().sample(rng_);
    }
    seen.insert(config_key(c));
    offspring_.push_back(individual_of(std::move(c)));
  }
}

std::vector<Optimizer::Proposal> Nsga2::propose(std::size_t n, TrialId first_id) {
  std::vector<Proposal> proposals;
  while (proposals.size() < n && next_to_ask_ < offspring_.size()) {
    auto& individual = offspring_[next_to_ask_++];
    individual.trial = first_id + proposals.size();
    proposals.push_back(
        {individual.config, fixed_fidelity(), static_cast<int>(evaluated_generations_), -1});
    ++awaiting_;
  }
  return proposals;
}

void Nsga2::observe(const TrialRecord& record) {
  auto it = std::find_if(offspring_.begin(), offspring_.begin() + next_to_ask_,
                         [&](const Individual& i) { return i.trial == record.request.id; });
  if (it == offspring_.begin() + next_to_ask_ || it->outcome) {
    throw std::logic_error("NSGA-II told about a trial it did not ask");
  }
  it->outcome = record.outcome;
  --awaiting_;
  if (awaiting_ == 0 && next_to_ask_ == offspring_.size()) complete_generation();
}

void Nsga2::complete_generation() {
  ++evaluated_generations_;
  std::vector<Individual> pool = std::move(survivors_);
  pool.insert(pool.end(), std::make_move_iterator(offspring_.begin()),
              std::make_move_iterator(offspring_.end()));
  const auto order = nsga2_order(pool);
  survivors_.clear();
  for (std::size_t k = 0; k < options_.population && k < order.size(); ++k) {
    survivors_.push_back(pool[order[k]]);
  }
  offspring_.clear();
  next_to_ask_ = 0;
  if (!search_finished()) breed();
}

const Nsga2::Individual& Nsga2::tournament() {
  const auto& a = survivors_[draw_index(rng_, survivors_.size())];
  const auto& b = survivors_[draw_index(rng_, survivors_.size())];
  if (a.rank != b.rank) return a.rank < b.rank ? a : b;
  if (a.crowding != b.crowding) return a.crowding > b.crowding ? a : b;
  return a.trial <= b.trial ? a : b;
}

namespace {

// Simulated binary crossover of two values in [0, 1] (Deb and Agrawal 1995, bounded form of
// Deb's NSGA-II code): children spread around the parents as much as the bounds allow.
std::pair<double, double> sbx(double y1, double y2, double eta, double u) {
  const double spread = y2 - y1;
  const double exponent = 1.0 / (eta + 1.0);
  const auto beta_q = [&](double beta) {
    const double alpha = 2.0 - std::pow(beta, -(eta + 1.0));
    return u <= 1.0 / alpha ? std::pow(u * alpha, exponent)
                            : std::pow(1.0 / (2.0 - u * alpha), exponent);
  };
  const double c1 = 0.5 * (y1 + y2 - beta_q(1.0 + 2.0 * y1 / spread) * spread);
  const double c2 = 0.5 * (y1 + y2 + beta_q(1.0 + 2.0 * (1.0 - y2) / spread) * spread);
  return {std::clamp(c1, 0.0, 1.0), std::clamp(c2, 0.0, 1.0)};
}

// Polynomial mutation of a value in [0, 1] (Deb and Goyal 1996, bounded form).
double polynomial_mutation(double y, double eta, double u) {
  const double exponent = 1.0 / (eta + 1.0);
  double delta = 0.0;
  if (u < 0.5) {
    const double value = 2.0 * u + (1.0 - 2.0 * u) * std::pow(1.0 - y, eta + 1.0);
    delta = std::pow(value, exponent) - 1.0;
  } else {
    const double value = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * std::pow(y, eta + 1.0);
    delta = 1.0 - std::pow(value, exponent);
  }
  return std::clamp(y + delta, 0.0, 1.0);
}

}  // namespace

void Nsga2::crossover(Config& a, Config& b) {
  for (const auto& p : space().parameters()) {
    const bool crossed = draw_unit(rng_) < 0.5;
    if (!crossed) continue;
    auto& va = a.at(p.name());
    auto& vb = b.at(p.name());
    if (!p.is_numeric()) {
      std::swap(va, vb);
      continue;
    }
    double y1 = std::clamp(p.to_unit(va), 0.0, 1.0);
    double y2 = std::clamp(p.to_unit(vb), 0.0, 1.0);
    if (std::abs(y1 - y2) <= 1e-14) continue;
    const bool swapped = y1 > y2;
    if (swapped) std::swap(y1, y2);
    auto [c1, c2] = sbx(y1, y2, options_.crossover_eta, draw_unit(rng_));
    if (draw_unit(rng_) < 0.5) std::swap(c1, c2);
    va = p.from_unit(c1);
    vb = p.from_unit(c2);
  }
}

void Nsga2::mutate(Config& c) {
  const auto& params = space().parameters();
  const double probability = options_.mutation_probability > 0.0
                                 ? options_.mutation_probability
                                 : 1.0 / static_cast<double>(params.size());
  for (const auto& p : params) {
    if (!(draw_unit(rng_) < probability)) continue;
    auto& v = c.at(p.name());
    if (p.is_numeric()) {
      v = p.from_unit(polynomial_mutation(std::clamp(p.to_unit(v), 0.0, 1.0), options_.mutation_eta,
                                          draw_unit(rng_)));
      continue;
    }
    // Categorical and boolean: uniform over the other values.
    const auto& values = p.values();
    if (values.size() < 2) continue;
    const auto at = p.index_of(v);
    std::size_t i = draw_index(rng_, values.size() - (at ? 1 : 0));
    if (at && i >= *at) ++i;
    v = values[i];
  }
}

void Nsga2::breed() {
  while (offspring_.size() < options_.population) {
    Config a = tournament().config;
    Config b = tournament().config;
    if (draw_unit(rng_) < options_.crossover_probability) crossover(a, b);
    mutate(a);
    mutate(b);
    offspring_.push_back(individual_of(std::move(a)));
    offspring_.push_back(individual_of(std::move(b)));
  }
}

}  // namespace slamtune::optim
