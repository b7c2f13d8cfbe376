#include "core/skewed_intervals.hpp"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "core/random.hpp"
#include "core/statistics.hpp"

namespace slamtune {

SkewedInterval log_t_interval(std::span<const double> values, double level) {
  if (values.size() < 2) throw std::invalid_argument("log_t_interval needs at least 2 values");
  std::vector<double> logs;
  logs.reserve(values.size());
  for (const double v : values) {
    if (!(v > 0.0)) throw std::invalid_argument("log_t_interval needs values > 0");
    logs.push_back(std::log(v));
  }
  const double n = static_cast<double>(logs.size());
  const double m = mean(logs);
  const double q = boost::math::quantile(boost::math::students_t_distribution<double>(n - 1.0),
                                         1.0 - (1.0 - level) / 2.0);
  const double half = q * std_sample(logs) / std::sqrt(n);
  return {std::exp(m), std::exp(m - half), std::exp(m + half)};
}

SkewedInterval bca_bootstrap_mean_interval(std::span<const double> values, double level,
                                           std::size_t resamples, std::uint64_t seed) {
  if (values.size() < 2) {
    throw std::invalid_argument("bca_bootstrap_mean_interval needs at least 2 values");
  }
  const std::size_t n = values.size();
  const double estimate = mean(values);
  Rng rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  std::vector<double> means(resamples);
  std::size_t below = 0, equal = 0;
  for (double& m : means) {
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) sum += values[pick(rng)];
    m = sum / static_cast<double>(n);
    below += m < estimate;
    equal += m == estimate;
  }
  std::sort(means.begin(), means.end());
  const boost::math::normal normal;
  // Bias correction: where the estimate sits in its bootstrap distribution (ties half-counted,
  // clamped so that a degenerate sample does not give an infinite z0).
  const double share = (static_cast<double>(below) + 0.5 * static_cast<double>(equal)) /
                       static_cast<double>(resamples);
  const double eps = 0.5 / static_cast<double>(resamples);
  const double z0 = boost::math::quantile(normal, std::clamp(share, eps, 1.0 - eps));
  // Acceleration from the jackknife means.
  const double total = estimate * static_cast<double>(n);
  double num = 0.0, den = 0.0;
  std::vector<double> jack(n);
  double jack_mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    jack[i] = (total - values[i]) / static_cast<double>(n - 1);
    jack_mean += jack[i] / static_cast<double>(n);
  }
  for (const double j : jack) {
    const double d = jack_mean - j;
    num += d * d * d;
    den += d * d;
  }
  const double a = den > 0.0 ? num / (6.0 * std::pow(den, 1.5)) : 0.0;
  const auto adjusted = [&](double alpha) {
    const double z = boost::math::quantile(normal, alpha);
    return boost::math::cdf(normal, z0 + (z0 + z) / (1.0 - a * (z0 + z)));
  };
  const auto quantile = [&](double p) {
    const double pos = std::clamp(p, 0.0, 1.0) * static_cast<double>(resamples - 1);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const auto hi = std::min(lo + 1, resamples - 1);
    return means[lo] + (pos - static_cast<double>(lo)) * (means[hi] - means[lo]);
  };
  const double tail = (1.0 - level) / 2.0;
  return {estimate, quantile(adjusted(tail)), quantile(adjusted(1.0 - tail))};
}

}  // namespace slamtune
