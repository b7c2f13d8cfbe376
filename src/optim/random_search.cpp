#include "optim/random_search.hpp"

#include <stdexcept>

#include "core/random_draw.hpp"

namespace slamtune::optim {
namespace {
// Spaces up to this many configs may be listed in memory when they get crowded.
constexpr std::uint64_t kMaxListed = std::uint64_t{1} << 24;
}  // namespace

RandomSearch::RandomSearch(SearchSpace space, std::uint64_t seed)
    : Optimizer(std::move(space)), rng_(seed) {
  cardinality_ = this->space().cardinality();
}

bool RandomSearch::search_finished() const {
  return cardinality_ && seen_.size() >= *cardinality_;
}

Config RandomSearch::draw_unseen() {
  const bool crowded =
      cardinality_ && *cardinality_ <= kMaxListed && seen_.size() * 2 >= *cardinality_;
  if (crowded && !dealing_) {
    dealing_ = true;
    for (std::uint64_t i = 0; i < *cardinality_; ++i) {
      if (!seen_.contains(config_key(space().config_at(i)))) remaining_.push_back(i);
    }
    // Fisher-Yates with the portable draw, so the order is the same everywhere.
    for (std::size_t i = remaining_.size(); i > 1; --i) {
      std::swap(remaining_[i - 1], remaining_[draw_index(rng_, i)]);
    }
  }
  if (dealing_) {
    if (remaining_.empty()) throw std::logic_error("random search: space exhausted");
    Config c = space().config_at(remaining_.back());
    remaining_.pop_back();
    seen_.insert(config_key(c));
    return c;
  }
  // Rejection: at most half the space is used here, so each draw is new with probability >= 1/2.
  for (;;) {
    Config c = space().sample(rng_);
    if (seen_.insert(config_key(c)).second) return c;
  }
}

std::vector<Optimizer::Proposal> RandomSearch::propose(std::size_t n, TrialId /*first_id*/) {
  std::vector<Proposal> proposals;
  while (proposals.size() < n && !search_finished())
    proposals.push_back({draw_unseen(), fixed_fidelity()});
  return proposals;
}

}  // namespace slamtune::optim
