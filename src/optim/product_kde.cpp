#include "optim/product_kde.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/random_draw.hpp"
#include "optim/parzen.hpp"

namespace slamtune::optim {

ProductKde::ProductKde(std::vector<KdeDimension> dims, std::vector<std::vector<double>> points,
                       double min_bandwidth)
    : dims_(std::move(dims)), points_(std::move(points)), min_bandwidth_(min_bandwidth) {
  if (points_.empty()) throw std::invalid_argument("a KDE needs at least one point");
  const double n = static_cast<double>(points_.size());
  const double d = static_cast<double>(dims_.size());
  for (std::size_t k = 0; k < dims_.size(); ++k) {
    double s = 0.0;
    double ss = 0.0;
    for (const auto& p : points_) {
      s += p[k];
      ss += p[k] * p[k];
    }
    const double mean = s / n;
    const double var = points_.size() > 1 ? std::max(0.0, (ss - n * mean * mean) / (n - 1)) : 0.0;
    double bw = 1.06 * std::sqrt(var) * std::pow(n, -1.0 / (4.0 + d));
    bw = std::max(bw, min_bandwidth_);
    if (dims_[k].categorical) {
      // Aitchison-Aitken needs lambda <= (c - 1) / c (uniform at the limit).
      const double c = static_cast<double>(dims_[k].categories);
      bw = std::min(bw, c > 1 ? (c - 1) / c : 0.0);
    }
    bandwidths_.push_back(bw);
  }
}

double ProductKde::pdf(const std::vector<double>& x) const {
  double sum = 0.0;
  for (const auto& p : points_) {
    double product = 1.0;
    for (std::size_t k = 0; k < dims_.size() && product > 0.0; ++k) {
      const double bw = bandwidths_[k];
      if (dims_[k].categorical) {
        const double c = static_cast<double>(dims_[k].categories);
        product *= (x[k] == p[k]) ? 1.0 - bw : (c > 1 ? bw / (c - 1) : 0.0);
      } else {
        const double z = (x[k] - p[k]) / bw;
        product *= std::exp(-0.5 * z * z) / (bw * std::sqrt(2.0 * std::numbers::pi));
      }
    }
    sum += product;
  }
  return sum / static_cast<double>(points_.size());
}

std::vector<double> ProductKde::sample(Rng& rng, double factor) const {
  const auto& centre = points_[draw_index(rng, points_.size())];
  std::vector<double> x(dims_.size());
  for (std::size_t k = 0; k < dims_.size(); ++k) {
    if (dims_[k].categorical) {
      x[k] = draw_unit(rng) < 1.0 - bandwidths_[k]
                 ? centre[k]
                 : static_cast<double>(draw_index(rng, dims_[k].categories));
    } else {
      x[k] =
          draw_truncated_normal(rng, centre[k], std::max(bandwidths_[k] * factor, min_bandwidth_));
    }
  }
  return x;
}

}  // namespace slamtune::optim
