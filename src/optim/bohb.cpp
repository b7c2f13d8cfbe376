#include "optim/bohb.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/random_draw.hpp"
#include "optim/product_kde.hpp"

namespace slamtune::optim {

Bohb::Bohb(SearchSpace space, BohbOptions options, std::uint64_t seed)
    : Hyperband(std::move(space), options.hyperband, seed), bohb_(options) {
  if (!(bohb_.top_fraction > 0.0 && bohb_.top_fraction < 1.0)) {
    throw std::invalid_argument("BOHB top_fraction must be in (0, 1)");
  }
  if (!(bohb_.random_fraction >= 0.0 && bohb_.random_fraction <= 1.0)) {
    throw std::invalid_argument("BOHB random_fraction must be in [0, 1]");
  }
  if (bohb_.n_samples < 1) throw std::invalid_argument("BOHB n_samples must be >= 1");
  if (!(bohb_.bandwidth_factor > 0.0)) throw std::invalid_argument("BOHB bandwidth_factor > 0");
  if (!(bohb_.min_bandwidth > 0.0)) throw std::invalid_argument("BOHB min_bandwidth must be > 0");
  min_points_ = bohb_.min_points != 0 ? bohb_.min_points : this->space().size() + 1;
}

void Bohb::on_result(const TrialRecord& record) {
  const Fidelity& fidelity = record.request.fidelity;
  auto& pool = observations_by_fidelity_[fidelity.frames_fraction];
  const auto [it, inserted] =
      pool.try_emplace(config_key(record.request.config), record.request.id);
  if (!inserted && trials()[it->second].request.fidelity.repeats <= fidelity.repeats) {
    it->second = record.request.id;
  }
}

Config Bohb::new_config(double resource) {
  if (draw_unit(rng()) >= bohb_.random_fraction) {
    if (auto c = from_model()) {
      ++model_based_;
      return *c;
    }
  }
  return Hyperband::new_config(resource);
}

std::optional<Config> Bohb::from_model() {
  // The highest fidelity with enough observations.
  const std::map<std::string, TrialId>* observed = nullptr;
  for (auto it = observations_by_fidelity_.rbegin(); it != observations_by_fidelity_.rend(); ++it) {
    if (it->second.size() >= min_points_ + 2) {
      observed = &it->second;
      break;
    }
  }
  if (!observed) return std::nullopt;

  std::vector<const TrialRecord*> ranked;
  for (const auto& [key, id] : *observed) ranked.push_back(&trials()[id]);
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const TrialRecord* a, const TrialRecord* b) { return ranks_before(*a, *b); });
  const double n = static_cast<double>(ranked.size());
  const auto n_ok = static_cast<std::size_t>(std::count_if(
      ranked.begin(), ranked.end(), [](const TrialRecord* r) { return r->outcome->ok(); }));
  const std::size_t n_good = std::min(
      n_ok, std::max(min_points_, static_cast<std::size_t>(std::floor(bohb_.top_fraction * n))));
  // At most ranked.size(): the threshold above keeps min_points_ <= ranked.size() - 2.
  const std::size_t n_bad = std::max(min_points_, ranked.size() - n_good);
  if (n_good == 0 || n_good >= ranked.size()) return std::nullopt;

  const auto& params = space().parameters();
  std::vector<KdeDimension> dims;
  for (const auto& p : params) {
    dims.push_back(p.is_numeric() ? KdeDimension{} : KdeDimension{true, p.values().size()});
  }
  const auto encode = [&](const Config& c) {
    std::vector<double> x;
    for (const auto& p : params) {
      const auto& v = c.at(p.name());
      x.push_back(p.is_numeric() ? std::clamp(p.to_unit(v), 0.0, 1.0)
                                 : static_cast<double>(p.index_of(v).value_or(0)));
    }
    return x;
  };
  const auto decode = [&](const std::vector<double>& x) {
    Config c;
    for (std::size_t k = 0; k < params.size(); ++k) {
      const auto& p = params[k];
      c[p.name()] = p.is_numeric() ? p.from_unit(x[k])
                                   : p.values()[static_cast<std::size_t>(std::llround(x[k]))];
    }
    return c;
  };
  // Ranks [begin, end) of the group, thinned evenly by rank to at most max_kde_points.
  const auto group = [&](std::size_t begin, std::size_t end) {
    std::vector<std::vector<double>> points;
    const std::size_t size = end - begin;
    const std::size_t keep = std::min(size, std::max<std::size_t>(bohb_.max_kde_points, 2));
    for (std::size_t k = 0; k < keep; ++k) {
      const std::size_t i = begin + (keep == size ? k : k * (size - 1) / (keep - 1));
      points.push_back(encode(ranked[i]->request.config));
    }
    return points;
  };
  auto good_points = group(0, n_good);
  auto bad_points = group(ranked.size() - n_bad, ranked.size());
  last_model_observations_ = ranked.size();
  const ProductKde l(dims, std::move(good_points), bohb_.min_bandwidth);
  const ProductKde g(dims, std::move(bad_points), bohb_.min_bandwidth);

  std::optional<Config> best;
  double best_score = -1.0;
  for (std::size_t s = 0; s < bohb_.n_samples; ++s) {
    // Snap to a valid config before scoring, so the score is that of what will run.
    Config c = decode(l.sample(rng(), bohb_.bandwidth_factor));
    const auto x = encode(c);
    const double score = l.pdf(x) / std::max(g.pdf(x), 1e-32);
    if (std::isfinite(score) && score > best_score) {
      best_score = score;
      best = std::move(c);
    }
  }
  return best;
}

}  // namespace slamtune::optim
