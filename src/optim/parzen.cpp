#include "optim/parzen.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/random_draw.hpp"

namespace slamtune::optim {
namespace {

double normal_cdf(double z) {
  return 0.5 * std::erfc(-z / std::numbers::sqrt2);
}

double min_sigma(std::size_t n) {
  return 1.0 / static_cast<double>(std::min<std::size_t>(100, n + 1));
}

}  // namespace

double unit_interval_mass(double mu, double sigma) {
  return std::max(normal_cdf((1.0 - mu) / sigma) - normal_cdf(-mu / sigma), 1e-300);
}

double draw_truncated_normal(Rng& rng, double mu, double sigma) {
  for (int attempt = 0; attempt < 64; ++attempt) {
    const double x = mu + sigma * draw_normal(rng);
    if (x >= 0.0 && x <= 1.0) return x;
  }
  return std::clamp(mu, 0.0, 1.0);  // mass in [0, 1] below ~1e-11: the mean is as good
}

void TruncatedGaussianMixture::add_kernel(double mu, double sigma, double weight) {
  mus_.push_back(mu);
  sigmas_.push_back(sigma);
  weights_.push_back(weight);
  log_norms_.push_back(
      std::log(sigma * std::sqrt(2.0 * std::numbers::pi) * unit_interval_mass(mu, sigma)));
  cumulative_.push_back((cumulative_.empty() ? 0.0 : cumulative_.back()) + weight);
}

TruncatedGaussianMixture TruncatedGaussianMixture::adaptive(std::span<const double> points,
                                                            double prior_weight) {
  TruncatedGaussianMixture m;
  m.prior_weight_ = prior_weight;
  std::vector<double> sorted(points.begin(), points.end());
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  const double lo = min_sigma(n);
  for (std::size_t i = 0; i < n; ++i) {
    double left = i > 0 ? sorted[i] - sorted[i - 1] : 0.0;
    double right = i + 1 < n ? sorted[i + 1] - sorted[i] : 0.0;
    if (n == 1) left = right = 1.0;  // hyperopt: a lone point gets the prior's width
    m.add_kernel(sorted[i], std::clamp(std::max(left, right), lo, 1.0), 1.0);
  }
  m.total_weight_ = static_cast<double>(n) + prior_weight;
  return m;
}

TruncatedGaussianMixture TruncatedGaussianMixture::binned(std::span<const double> counts, double sd,
                                                          double prior_weight) {
  TruncatedGaussianMixture m;
  m.binned_ = true;
  m.bins_ = counts.size();
  m.prior_weight_ = prior_weight;
  double n = 0.0;
  for (const double c : counts) n += c;
  const auto whole = static_cast<std::size_t>(n);
  const double scott = 1.06 * sd * std::pow(std::max(n, 1.0), -0.2);
  m.bin_sigma_ =
      std::clamp(scott, std::max(min_sigma(whole), 1.5 / static_cast<double>(m.bins_)), 1.0);
  for (std::size_t b = 0; b < m.bins_; ++b) {
    m.add_kernel((static_cast<double>(b) + 0.5) / static_cast<double>(m.bins_), m.bin_sigma_,
                 counts[b]);
  }
  m.total_weight_ = n + prior_weight;
  return m;
}

double TruncatedGaussianMixture::pdf(double x) const {
  double sum = prior_weight_;  // the uniform prior's density on [0, 1] is 1
  std::size_t begin = 0;
  std::size_t end = mus_.size();
  if (binned_) {
    const double reach = 4.0 * bin_sigma_ * static_cast<double>(bins_);
    const double centre = x * static_cast<double>(bins_);
    begin = static_cast<std::size_t>(std::max(0.0, std::floor(centre - reach)));
    end = static_cast<std::size_t>(
        std::min(static_cast<double>(bins_), std::ceil(centre + reach) + 1.0));
  }
  for (std::size_t k = begin; k < end; ++k) {
    if (weights_[k] == 0.0) continue;
    const double z = (x - mus_[k]) / sigmas_[k];
    sum += weights_[k] * std::exp(-0.5 * z * z - log_norms_[k]);
  }
  return sum / total_weight_;
}

double TruncatedGaussianMixture::log_pdf(double x) const {
  return std::log(pdf(x));
}

double TruncatedGaussianMixture::sample(Rng& rng) const {
  const double u = draw_unit(rng) * total_weight_;
  if (u < prior_weight_ || cumulative_.empty()) return draw_unit(rng);
  const double target = u - prior_weight_;
  auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), target);
  if (it == cumulative_.end()) --it;
  const auto k = static_cast<std::size_t>(it - cumulative_.begin());
  return draw_truncated_normal(rng, mus_[k], sigmas_[k]);
}

SmoothedCategorical::SmoothedCategorical(std::span<const double> counts, double prior_weight) {
  if (counts.empty()) throw std::invalid_argument("a categorical needs at least one category");
  double n = 0.0;
  for (const double c : counts) n += c;
  const double k = static_cast<double>(counts.size());
  for (const double c : counts) p_.push_back((c + prior_weight / k) / (n + prior_weight));
}

std::size_t SmoothedCategorical::sample(Rng& rng) const {
  double u = draw_unit(rng);
  for (std::size_t k = 0; k < p_.size(); ++k) {
    if (u < p_[k]) return k;
    u -= p_[k];
  }
  return p_.size() - 1;
}

}  // namespace slamtune::optim
