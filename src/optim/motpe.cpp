#include "optim/motpe.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace slamtune::optim {

TpeOptions motpe_default_options() {
  TpeOptions o;
  o.gamma = 0.10;
  return o;
}

MoTpe::MoTpe(SearchSpace space, TpeOptions options, std::uint64_t seed)
    : Optimizer(std::move(space)), options_(options), rng_(seed), model_(this->space(), options) {}

std::vector<TrialId> MoTpe::good_group() {
  if (!good_stale_) return good_;
  good_stale_ = false;
  good_.clear();
  if (successes_.empty()) return good_;
  const auto wanted = static_cast<std::size_t>(
      std::ceil(options_.gamma * static_cast<double>(std::max<std::size_t>(told_, 1))));
  const std::size_t n_good =
      std::clamp<std::size_t>(std::min(wanted, options_.max_good), 1, successes_.size());
  for (const auto& front : non_dominated_fronts(successes_)) {
    if (good_.size() + front.size() <= n_good) {
      for (const std::size_t i : front) good_.push_back(success_ids_[i]);
      if (good_.size() == n_good) break;
      continue;
    }
    // The front that does not fit: the members that together dominate the most, measured
    // against a point just beyond the front's worst in every objective (so that each member,
    // the extremes included, adds a positive volume).
    std::vector<std::vector<double>> values;
    for (const std::size_t i : front) values.push_back(successes_[i].values);
    std::vector<double> reference(values.front().size(), -std::numeric_limits<double>::infinity());
    for (const auto& v : values) {
      for (std::size_t k = 0; k < reference.size(); ++k)
        reference[k] = std::max(reference[k], v[k]);
    }
    for (double& r : reference) {
      r = std::max(1.1 * r, 0.9 * r);
      if (r == 0.0) r = 1e-12;
    }
    std::vector<std::size_t> members(front.size());
    for (std::size_t m = 0; m < members.size(); ++m) members[m] = m;
    for (const std::size_t m :
         greedy_hypervolume_subset(values, members, n_good - good_.size(), reference)) {
      good_.push_back(success_ids_[front[m]]);
    }
    break;
  }
  std::sort(good_.begin(), good_.end());
  return good_;
}

std::vector<Optimizer::Proposal> MoTpe::propose(std::size_t n, TrialId first_id) {
  std::vector<Proposal> proposals;
  for (std::size_t k = 0; k < n; ++k) {
    const TrialId id = first_id + k;
    std::optional<Config> c;
    if (id >= options_.n_startup) c = model_.suggest_given(good_group(), rng_);
    if (!c) c = space().sample(rng_);
    if (options_.constant_liar) model_.add(id, *c);
    proposals.push_back({std::move(*c), fixed_fidelity()});
  }
  return proposals;
}

void MoTpe::observe(const TrialRecord& record) {
  if (!options_.constant_liar) model_.add(record.request.id, record.request.config);
  ++told_;
  good_stale_ = true;
  if (!record.outcome->ok()) return;
  success_ids_.push_back(record.request.id);
  successes_.push_back({record.outcome->values(), record.outcome->violation()});
}

}  // namespace slamtune::optim
