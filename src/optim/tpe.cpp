#include "optim/tpe.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "optim/parzen.hpp"

namespace slamtune::optim {

TpeModel::TpeModel(const SearchSpace& space, TpeOptions options)
    : space_(space), options_(options) {
  if (!(options_.gamma > 0.0 && options_.gamma <= 1.0)) {
    throw std::invalid_argument("TPE gamma must be in (0, 1]");
  }
  if (options_.max_good < 1) throw std::invalid_argument("TPE max_good must be >= 1");
  if (options_.n_candidates < 1) throw std::invalid_argument("TPE n_candidates must be >= 1");
  if (options_.bins < 8) throw std::invalid_argument("TPE bins must be >= 8");
  if (!(options_.prior_weight > 0.0)) throw std::invalid_argument("TPE prior_weight must be > 0");
  const auto& params = space_.parameters();
  for (std::size_t i = 0; i < params.size(); ++i) {
    if (params[i].is_numeric()) {
      numeric_.push_back(i);
      bin_counts_.emplace_back(options_.bins, 0.0);
      sum_.push_back(0.0);
      sum_sq_.push_back(0.0);
    } else {
      categorical_.push_back(i);
      category_counts_.emplace_back(params[i].values().size(), 0.0);
    }
  }
}

std::size_t TpeModel::bin_of(double unit) const {
  const auto b =
      static_cast<std::size_t>(std::clamp(unit, 0.0, 1.0) * static_cast<double>(options_.bins));
  return std::min(b, options_.bins - 1);
}

TpeModel::Encoded TpeModel::encode(const Config& config) const {
  const auto& params = space_.parameters();
  Encoded e;
  for (const std::size_t i : numeric_) {
    e.unit.push_back(std::clamp(params[i].to_unit(config.at(params[i].name())), 0.0, 1.0));
  }
  for (const std::size_t i : categorical_) {
    const auto k = params[i].index_of(config.at(params[i].name()));
    if (!k)
      throw std::invalid_argument("TPE: config value outside the space for " + params[i].name());
    e.category.push_back(*k);
  }
  return e;
}

void TpeModel::add(TrialId id, const Config& config) {
  if (id >= encoded_.size()) {
    encoded_.resize(id + 1);
    present_.resize(id + 1, false);
  }
  if (present_[id]) return;
  encoded_[id] = encode(config);
  present_[id] = true;
  ++pool_;
  const auto& e = encoded_[id];
  for (std::size_t j = 0; j < numeric_.size(); ++j) {
    bin_counts_[j][bin_of(e.unit[j])] += 1.0;
    sum_[j] += e.unit[j];
    sum_sq_[j] += e.unit[j] * e.unit[j];
  }
  for (std::size_t j = 0; j < categorical_.size(); ++j) category_counts_[j][e.category[j]] += 1.0;
}

void TpeModel::set_value(TrialId id, std::optional<double> value) {
  if (id >= present_.size() || !present_[id])
    throw std::logic_error("TPE: value of an unknown trial");
  ++told_;
  if (value) ranked_.insert({*value, id});
}

std::optional<Config> TpeModel::suggest(Rng& rng) const {
  if (ranked_.empty()) return std::nullopt;
  const auto wanted = static_cast<std::size_t>(
      std::ceil(options_.gamma * static_cast<double>(std::max<std::size_t>(told_, 1))));
  const std::size_t n_good =
      std::clamp<std::size_t>(std::min(wanted, options_.max_good), 1, ranked_.size());
  std::vector<TrialId> good;
  for (auto it = ranked_.begin(); good.size() < n_good; ++it) good.push_back(it->second);
  return suggest_given(good, rng);
}

std::optional<Config> TpeModel::suggest_given(std::span<const TrialId> good, Rng& rng) const {
  if (good.empty()) return std::nullopt;
  const std::size_t n_good = good.size();
  std::vector<bool> is_good(encoded_.size(), false);
  for (const TrialId id : good) {
    if (id >= present_.size() || !present_[id] || is_good[id]) {
      throw std::logic_error("TPE: the good group names an unknown or repeated trial");
    }
    is_good[id] = true;
  }
  const std::size_t n_bad = pool_ - n_good;
  const bool bad_binned = n_bad > options_.exact_limit;
  const bool good_binned = n_good > options_.exact_limit;

  // The bad trials listed one by one only when few (the exact estimator needs each point).
  std::vector<TrialId> bad;
  if (!bad_binned) {
    for (TrialId id = 0; id < encoded_.size(); ++id) {
      if (present_[id] && !is_good[id]) bad.push_back(id);
    }
  }

  const auto& params = space_.parameters();
  std::vector<TruncatedGaussianMixture> l;
  std::vector<TruncatedGaussianMixture> g;
  for (std::size_t j = 0; j < numeric_.size(); ++j) {
    std::vector<double> good_points;
    for (const TrialId id : good) good_points.push_back(encoded_[id].unit[j]);
    if (good_binned) {
      std::vector<double> counts(options_.bins, 0.0);
      double s = 0.0;
      double ss = 0.0;
      for (const double u : good_points) {
        counts[bin_of(u)] += 1.0;
        s += u;
        ss += u * u;
      }
      const double n = static_cast<double>(good_points.size());
      l.push_back(TruncatedGaussianMixture::binned(
          counts, std::sqrt(std::max(0.0, ss / n - (s / n) * (s / n))), options_.prior_weight));
    } else {
      l.push_back(TruncatedGaussianMixture::adaptive(good_points, options_.prior_weight));
    }
    if (bad_binned) {
      // All pooled counts minus the good ones: O(bins + n_good), independent of the history.
      std::vector<double> counts = bin_counts_[j];
      double s = sum_[j];
      double ss = sum_sq_[j];
      for (const double u : good_points) {
        counts[bin_of(u)] -= 1.0;
        s -= u;
        ss -= u * u;
      }
      const double n = static_cast<double>(n_bad);
      g.push_back(TruncatedGaussianMixture::binned(
          counts, std::sqrt(std::max(0.0, ss / n - (s / n) * (s / n))), options_.prior_weight));
    } else {
      std::vector<double> bad_points;
      for (const TrialId id : bad) bad_points.push_back(encoded_[id].unit[j]);
      g.push_back(TruncatedGaussianMixture::adaptive(bad_points, options_.prior_weight));
    }
  }
  std::vector<SmoothedCategorical> lc;
  std::vector<SmoothedCategorical> gc;
  for (std::size_t j = 0; j < categorical_.size(); ++j) {
    std::vector<double> good_counts(category_counts_[j].size(), 0.0);
    for (const TrialId id : good) good_counts[encoded_[id].category[j]] += 1.0;
    std::vector<double> bad_counts = category_counts_[j];
    for (std::size_t k = 0; k < bad_counts.size(); ++k) bad_counts[k] -= good_counts[k];
    lc.emplace_back(good_counts, options_.prior_weight);
    gc.emplace_back(bad_counts, options_.prior_weight);
  }

  Config best;
  double best_score = -std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < options_.n_candidates; ++c) {
    Config candidate;
    double score = 0.0;
    for (std::size_t j = 0; j < numeric_.size(); ++j) {
      const auto& p = params[numeric_[j]];
      // Snap to a valid value first, so the score is that of the config that will run.
      ParamValue v = p.from_unit(l[j].sample(rng));
      const double u = std::clamp(p.to_unit(v), 0.0, 1.0);
      score += l[j].log_pdf(u) - g[j].log_pdf(u);
      candidate[p.name()] = std::move(v);
    }
    for (std::size_t j = 0; j < categorical_.size(); ++j) {
      const auto& p = params[categorical_[j]];
      const std::size_t k = lc[j].sample(rng);
      score += std::log(lc[j].pdf(k)) - std::log(gc[j].pdf(k));
      candidate[p.name()] = p.values()[k];
    }
    if (score > best_score) {
      best_score = score;
      best = std::move(candidate);
    }
  }
  return best;
}

Tpe::Tpe(SearchSpace space, TpeOptions options, std::uint64_t seed)
    : Optimizer(std::move(space)), options_(options), rng_(seed), model_(this->space(), options) {}

std::vector<Optimizer::Proposal> Tpe::propose(std::size_t n, TrialId first_id) {
  std::vector<Proposal> proposals;
  for (std::size_t k = 0; k < n; ++k) {
    const TrialId id = first_id + k;
    std::optional<Config> c;
    if (id >= options_.n_startup) c = model_.suggest(rng_);
    if (!c) c = space().sample(rng_);
    if (options_.constant_liar) model_.add(id, *c);
    proposals.push_back({std::move(*c), fixed_fidelity()});
  }
  return proposals;
}

void Tpe::observe(const TrialRecord& record) {
  if (!options_.constant_liar) model_.add(record.request.id, record.request.config);
  std::optional<double> value;
  if (record.outcome->ok()) value = record.outcome->value();
  model_.set_value(record.request.id, value);
}

}  // namespace slamtune::optim
