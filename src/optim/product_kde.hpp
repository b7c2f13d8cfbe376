#pragma once
// A multivariate kernel density estimate with product kernels, as BOHB uses (Falkner, Klein,
// Hutter, ICML 2018, after statsmodels' KDEMultivariate): Gaussian kernels on numeric
// dimensions (unit space) and Aitchison-Aitken kernels on categorical ones, bandwidths by the
// normal reference rule 1.06 * sd * n^(-1/(4+d)), floored at min_bandwidth.
// Unlike TPE's per-parameter estimators it models the parameters jointly, so interactions
// between parameters shape where BOHB samples.

#include <cstddef>
#include <vector>

#include "core/random.hpp"

namespace slamtune::optim {

struct KdeDimension {
  bool categorical = false;
  std::size_t categories = 0;  // categorical only
};

class ProductKde {
 public:
  // `points[i][d]`: unit coordinate (numeric) or category index (categorical) of point i.
  ProductKde(std::vector<KdeDimension> dims, std::vector<std::vector<double>> points,
             double min_bandwidth);

  double pdf(const std::vector<double>& x) const;
  // A draw around a random point, bandwidths widened by `factor` (BOHB's bandwidth_factor):
  // truncated Gaussian per numeric dimension, for a categorical one the point's category with
  // probability 1 - bandwidth, else a uniform category.
  std::vector<double> sample(Rng& rng, double factor) const;
  const std::vector<double>& bandwidths() const { return bandwidths_; }
  std::size_t size() const { return points_.size(); }

 private:
  std::vector<KdeDimension> dims_;
  std::vector<std::vector<double>> points_;
  std::vector<double> bandwidths_;
  double min_bandwidth_;
};

}  // namespace slamtune::optim
