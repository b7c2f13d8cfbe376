#pragma once
// Parzen estimators on the unit interval, the building blocks of TPE (Bergstra et al., NIPS
// 2011): a mixture of Gaussians truncated to [0, 1], one per observation, plus a uniform prior
// component; and a smoothed categorical distribution.
//
// Two evaluations of the same kind of density:
// - exact: one kernel per point, bandwidth from the distance to its neighbours (hyperopt's
//   adaptive Parzen estimator), clipped to [1/min(100, n+1), 1];
// - binned: for thousands of points, counts in equal bins and one bandwidth (Scott's rule,
//   clipped the same way and to >= 1.5 bins), so a density costs O(bins in 4 sigma) instead of
//   O(points). TPE's bad group grows with the history; binning keeps ask() flat.

#include <cstddef>
#include <span>
#include <vector>

#include "core/random.hpp"

namespace slamtune::optim {

class TruncatedGaussianMixture {
 public:
  // Exact estimator over `points` (each in [0, 1]) with a uniform prior of weight prior_weight.
  static TruncatedGaussianMixture adaptive(std::span<const double> points, double prior_weight);
  // Binned estimator over counts[b] points in bin b (centres (b + 0.5)/bins). `points` is the
  // total count; `sd` the points' standard deviation (for Scott's rule).
  static TruncatedGaussianMixture binned(std::span<const double> counts, double sd,
                                         double prior_weight);

  double pdf(double x) const;
  double log_pdf(double x) const;
  double sample(Rng& rng) const;
  std::size_t components() const { return mus_.size(); }

 private:
  void add_kernel(double mu, double sigma, double weight);

  // Exact form: every kernel. Binned form: kernels at bin centres with one sigma, weights the
  // counts; pdf() then only visits the bins within 4 sigma of x.
  std::vector<double> mus_;
  std::vector<double> sigmas_;
  std::vector<double> weights_;
  std::vector<double> log_norms_;   // log(sigma * sqrt(2 pi) * mass in [0, 1])
  std::vector<double> cumulative_;  // for sampling a component; last = total weight
  double prior_weight_ = 1.0;
  double total_weight_ = 1.0;
  bool binned_ = false;
  double bin_sigma_ = 0.0;
  std::size_t bins_ = 0;
};

// A categorical distribution: (count_k + prior_weight / K) / (n + prior_weight).
class SmoothedCategorical {
 public:
  SmoothedCategorical(std::span<const double> counts, double prior_weight);
  double pdf(std::size_t k) const { return p_[k]; }
  std::size_t sample(Rng& rng) const;

 private:
  std::vector<double> p_;
};

// Mass of N(mu, sigma) in [0, 1].
double unit_interval_mass(double mu, double sigma);
// A draw of N(mu, sigma) truncated to [0, 1] (rejection; mu is expected in [0, 1]).
double draw_truncated_normal(Rng& rng, double mu, double sigma);

}  // namespace slamtune::optim
