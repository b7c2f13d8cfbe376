#include "core/paired_tests.hpp"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "core/statistics.hpp"

namespace slamtune {

namespace {

// Average ranks (1-based) of |d|, doubled so that they are integers (an average of k
// consecutive ranks is a multiple of 1/2).
std::vector<std::size_t> doubled_abs_ranks(const std::vector<double>& d) {
  std::vector<std::size_t> order(d.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return std::fabs(d[a]) < std::fabs(d[b]); });
  std::vector<std::size_t> ranks(d.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && std::fabs(d[order[j + 1]]) == std::fabs(d[order[i]])) ++j;
    const std::size_t doubled = (i + 1) + (j + 1);  // 2 x the mean of ranks i+1 .. j+1
    for (std::size_t k = i; k <= j; ++k) ranks[order[k]] = doubled;
    i = j + 1;
  }
  return ranks;
}

}  // namespace

WilcoxonTest wilcoxon_signed_rank(std::span<const double> differences) {
  std::vector<double> d;
  d.reserve(differences.size());
  for (const double x : differences) {
    if (std::isnan(x)) throw std::invalid_argument("wilcoxon_signed_rank: NaN difference");
    if (x != 0.0) d.push_back(x);
  }
  WilcoxonTest test;
  test.n = d.size();
  if (d.empty()) return test;
  const auto ranks = doubled_abs_ranks(d);
  std::size_t w2 = 0;  // doubled W+
  std::size_t total2 = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    total2 += ranks[i];
    if (d[i] > 0) w2 += ranks[i];
  }
  test.w_plus = static_cast<double>(w2) / 2.0;
  if (d.size() <= kExactWilcoxonMaxN) {
    // probability[s]: P(doubled W+ = s) over the 2^n equally likely sign assignments.
    std::vector<double> probability(total2 + 1, 0.0);
    probability[0] = 1.0;
    std::size_t reach = 0;
    for (const std::size_t r : ranks) {
      // Rank r is either negative (s unchanged) or positive (s - r before): descending s reads
      // each old value before it is overwritten.
      for (std::size_t s = reach + r + 1; s-- > 0;) {
        probability[s] = 0.5 * probability[s] + (s >= r ? 0.5 * probability[s - r] : 0.0);
      }
      reach += r;
    }
    double at_least = 0.0, at_most = 0.0;
    for (std::size_t s = 0; s <= total2; ++s) {
      if (s >= w2) at_least += probability[s];
      if (s <= w2) at_most += probability[s];
    }
    test.p_greater = std::min(1.0, at_least);
    test.p_less = std::min(1.0, at_most);
    test.exact = true;
  } else {
    // Normal approximation with the tie-corrected variance and a continuity correction.
    const double n = static_cast<double>(d.size());
    const double mean_w = n * (n + 1.0) / 4.0;
    double variance = n * (n + 1.0) * (2.0 * n + 1.0) / 24.0;
    std::vector<std::size_t> sorted = ranks;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 0; i < sorted.size();) {
      std::size_t j = i;
      while (j < sorted.size() && sorted[j] == sorted[i]) ++j;
      const double t = static_cast<double>(j - i);
      variance -= (t * t * t - t) / 48.0;
      i = j;
    }
    const boost::math::normal normal;
    const double sd = std::sqrt(std::max(variance, std::numeric_limits<double>::min()));
    test.p_greater =
        boost::math::cdf(boost::math::complement(normal, (test.w_plus - mean_w - 0.5) / sd));
    test.p_less = boost::math::cdf(normal, (test.w_plus - mean_w + 0.5) / sd);
  }
  test.p_two_sided = std::min(1.0, 2.0 * std::min(test.p_greater, test.p_less));
  return test;
}

double wilcoxon_smallest_p(std::size_t n) {
  return std::ldexp(1.0, -static_cast<int>(n));
}

std::vector<double> holm_adjust(std::span<const double> p_values) {
  const std::size_t m = p_values.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return p_values[a] < p_values[b]; });
  std::vector<double> adjusted(m, 1.0);
  double running = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    const double scaled = std::min(1.0, static_cast<double>(m - i) * p_values[order[i]]);
    running = std::max(running, scaled);
    adjusted[order[i]] = running;
  }
  return adjusted;
}

std::vector<double> paired_log_ratios(std::span<const std::optional<double>> default_runs,
                                      std::span<const std::optional<double>> candidate_runs) {
  if (default_runs.size() != candidate_runs.size()) {
    throw std::invalid_argument("paired_log_ratios: the two lists of runs differ in length");
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> d;
  d.reserve(default_runs.size());
  for (std::size_t i = 0; i < default_runs.size(); ++i) {
    const auto& a = default_runs[i];
    const auto& b = candidate_runs[i];
    if (a && b) {
      // A perfect run (ATE 0) is as good as it gets: the ratio's floor keeps it finite.
      constexpr double kFloor = 1e-12;
      d.push_back(std::log(std::max(*a, kFloor) / std::max(*b, kFloor)));
    } else if (a) {
      d.push_back(-kInf);
    } else if (b) {
      d.push_back(kInf);
    } else {
      d.push_back(0.0);
    }
  }
  return d;
}

std::optional<PairedReduction> paired_reduction(std::span<const double> log_ratios, double level) {
  if (log_ratios.size() < 2) return std::nullopt;
  for (const double d : log_ratios) {
    if (!std::isfinite(d)) return std::nullopt;
  }
  PairedReduction r;
  r.n = log_ratios.size();
  const double m = mean(log_ratios);
  const double s = std_sample(log_ratios);
  const double n = static_cast<double>(r.n);
  const boost::math::students_t t_dist(n - 1.0);
  const double q = boost::math::quantile(t_dist, 1.0 - (1.0 - level) / 2.0);
  const double half = q * s / std::sqrt(n);
  const auto reduction = [](double d) { return 100.0 * (1.0 - std::exp(-d)); };
  r.reduction_percent = reduction(m);
  r.lower_percent = reduction(m - half);
  r.upper_percent = reduction(m + half);
  if (s == 0.0) {
    r.p_value = m == 0.0 ? 1.0 : 0.0;
  } else {
    const double t = m / (s / std::sqrt(n));
    r.p_value = 2.0 * boost::math::cdf(boost::math::complement(t_dist, std::fabs(t)));
  }
  return r;
}

}  // namespace slamtune
