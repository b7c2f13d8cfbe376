#include "core/significance.hpp"

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

#include "core/random.hpp"
#include "core/statistics.hpp"

namespace slamtune {

std::string to_string(PValueMethod method) {
  switch (method) {
    case PValueMethod::exact_permutation:
      return "exact";
    case PValueMethod::t_approximation:
      return "t";
    case PValueMethod::undefined:
      break;
  }
  return "undefined";
}

namespace {

bool is_constant(std::span<const double> v) {
  return std::adjacent_find(v.begin(), v.end(), std::not_equal_to<>()) == v.end();
}

double two_sided_t_p(double t, double df) {
  if (!std::isfinite(t)) return 0.0;
  const boost::math::students_t_distribution<double> dist(df);
  return std::min(1.0, 2.0 * boost::math::cdf(boost::math::complement(dist, std::fabs(t))));
}

// Exact two-sided p: fraction of all permutations of y's ranks whose |rho| reaches the observed.
double exact_permutation_p(const std::vector<double>& rx, std::vector<double> ry, double rho) {
  // Permuting ry leaves both sums of squares unchanged, so rho is proportional to
  // sum((rx - mean) * ry); only that dot product is recomputed per permutation.
  const double mx = mean(rx);
  const double my = mean(ry);
  std::vector<double> cx(rx.size());
  double sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < rx.size(); ++i) {
    cx[i] = rx[i] - mx;
    sxx += cx[i] * cx[i];
    syy += (ry[i] - my) * (ry[i] - my);
  }
  const double scale = std::sqrt(sxx * syy);
  const double threshold = std::fabs(rho) - 1e-12;
  std::sort(ry.begin(), ry.end());
  std::size_t total = 0;
  std::size_t extreme = 0;
  // next_permutation walks the distinct orderings of a multiset. Tied ranks are equal values,
  // and every distinct ordering stands for the same number of raw permutations (the product of
  // the tie groups' factorials), so counting distinct orderings gives the same fraction.
  do {
    ++total;
    const double dot = std::inner_product(cx.begin(), cx.end(), ry.begin(), 0.0);
    if (std::fabs(dot / scale) >= threshold) ++extreme;
  } while (std::next_permutation(ry.begin(), ry.end()));
  return static_cast<double>(extreme) / static_cast<double>(total);
}

}  // namespace

SpearmanTest spearman_test(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size()) throw std::invalid_argument("spearman_test: x and y differ in length");
  SpearmanTest result;
  result.n = x.size();
  if (x.size() < 3 || is_constant(x) || is_constant(y)) return result;
  const auto rx = average_ranks(x);
  const auto ry = average_ranks(y);
  result.rho = pearson(rx, ry);
  if (x.size() <= kExactSpearmanMaxN) {
    result.p_value = exact_permutation_p(rx, ry, result.rho);
    result.method = PValueMethod::exact_permutation;
  } else {
    const double n = static_cast<double>(x.size());
    const double r2 = std::min(result.rho * result.rho, 1.0);
    const double t = r2 >= 1.0 ? INFINITY : result.rho * std::sqrt((n - 2.0) / (1.0 - r2));
    result.p_value = two_sided_t_p(t, n - 2.0);
    result.method = PValueMethod::t_approximation;
  }
  return result;
}

BootstrapInterval bootstrap_spearman_interval(std::span<const double> x, std::span<const double> y,
                                              std::size_t resamples, double level,
                                              std::uint64_t seed) {
  if (x.size() != y.size()) {
    throw std::invalid_argument("bootstrap_spearman_interval: x and y differ in length");
  }
  if (!(level > 0.0 && level < 1.0)) throw std::invalid_argument("level must be in (0, 1)");
  BootstrapInterval interval;
  interval.level = level;
  if (x.size() < 3 || resamples == 0) return interval;
  Rng rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, x.size() - 1);
  std::vector<double> rhos;
  rhos.reserve(resamples);
  std::vector<double> bx(x.size());
  std::vector<double> by(y.size());
  for (std::size_t b = 0; b < resamples; ++b) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      const std::size_t j = pick(rng);
      bx[i] = x[j];
      by[i] = y[j];
    }
    rhos.push_back(spearman(bx, by));
  }
  std::sort(rhos.begin(), rhos.end());
  // Percentile method with linear interpolation between order statistics.
  const auto quantile = [&](double q) {
    const double pos = q * static_cast<double>(rhos.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const auto hi = std::min(lo + 1, rhos.size() - 1);
    const double frac = pos - static_cast<double>(lo);
    return rhos[lo] + frac * (rhos[hi] - rhos[lo]);
  };
  interval.lower = quantile((1.0 - level) / 2.0);
  interval.upper = quantile(1.0 - (1.0 - level) / 2.0);
  interval.resamples = resamples;
  return interval;
}

WelchTest welch_t_test(std::span<const double> a, std::span<const double> b) {
  if (a.size() < 2 || b.size() < 2) {
    throw std::invalid_argument("welch_t_test needs at least 2 values on each side");
  }
  WelchTest result;
  const double na = static_cast<double>(a.size());
  const double nb = static_cast<double>(b.size());
  const double va = std_sample(a) * std_sample(a) / na;
  const double vb = std_sample(b) * std_sample(b) / nb;
  result.mean_difference = mean(a) - mean(b);
  if (va + vb == 0.0) {
    result.p_value = result.mean_difference == 0.0 ? 1.0 : 0.0;
    result.t =
        result.mean_difference == 0.0 ? 0.0 : std::copysign(INFINITY, result.mean_difference);
    result.degrees_of_freedom = na + nb - 2.0;
    return result;
  }
  result.t = result.mean_difference / std::sqrt(va + vb);
  // Welch-Satterthwaite degrees of freedom.
  result.degrees_of_freedom = (va + vb) * (va + vb) / (va * va / (na - 1.0) + vb * vb / (nb - 1.0));
  result.p_value = two_sided_t_p(result.t, result.degrees_of_freedom);
  return result;
}

}  // namespace slamtune
