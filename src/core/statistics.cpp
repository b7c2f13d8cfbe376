#include "core/statistics.hpp"

#include "core/skewed_intervals.hpp"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace slamtune {

double mean(std::span<const double> values) {
  if (values.empty()) return 0.0;
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

namespace {
double sum_squared_deviation(std::span<const double> values) {
  const double m = mean(values);
  double sum = 0.0;
  for (double v : values) sum += (v - m) * (v - m);
  return sum;
}
}  // namespace

double std_population(std::span<const double> values) {
  if (values.empty()) return 0.0;
  return std::sqrt(sum_squared_deviation(values) / static_cast<double>(values.size()));
}

double std_sample(std::span<const double> values) {
  if (values.size() < 2) return 0.0;
  return std::sqrt(sum_squared_deviation(values) / static_cast<double>(values.size() - 1));
}

double median(std::span<const double> values) {
  if (values.empty()) return 0.0;
  std::vector<double> copy(values.begin(), values.end());
  const std::size_t mid = copy.size() / 2;
  std::nth_element(copy.begin(), copy.begin() + static_cast<std::ptrdiff_t>(mid), copy.end());
  const double upper = copy[mid];
  if (copy.size() % 2 == 1) return upper;
  const double lower =
      *std::max_element(copy.begin(), copy.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

Summary summarize(std::span<const double> values) {
  Summary s;
  s.n = values.size();
  if (values.empty()) return s;
  s.mean = mean(values);
  s.std_sample = std_sample(values);
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  s.min = *lo;
  s.max = *hi;
  return s;
}

double interval_quantile(std::size_t n, double level, IntervalKind kind) {
  if (!(level > 0.0 && level < 1.0))
    throw std::invalid_argument("confidence level must be in (0, 1)");
  const double p = 1.0 - (1.0 - level) / 2.0;
  if (kind == IntervalKind::normal_z || n < 2) {
    return boost::math::quantile(boost::math::normal_distribution<double>(), p);
  }
  return boost::math::quantile(
      boost::math::students_t_distribution<double>(static_cast<double>(n - 1)), p);
}

std::string to_string(IntervalKind kind) {
  switch (kind) {
    case IntervalKind::student_t:
      return "t";
    case IntervalKind::normal_z:
      return "z";
    case IntervalKind::log_t:
      return "log-t";
    case IntervalKind::bootstrap:
      return "bootstrap";
  }
  return "?";
}

std::optional<IntervalKind> parse_interval_kind(std::string_view word) {
  if (word == "t" || word == "student_t") return IntervalKind::student_t;
  if (word == "z" || word == "normal") return IntervalKind::normal_z;
  if (word == "log-t" || word == "log_t") return IntervalKind::log_t;
  if (word == "bootstrap" || word == "bca") return IntervalKind::bootstrap;
  return std::nullopt;
}

std::string interval_warning(std::size_t n, IntervalKind kind) {
  // Thresholds from the coverage simulation (bench/interval_coverage): below them the nominal
  // 95 % interval of a log-normal ATE (sigma 0.3-0.5) covers clearly less, or means little.
  if (n < 2) return "fewer than 2 successful runs: no interval";
  switch (kind) {
    case IntervalKind::student_t:
    case IntervalKind::normal_z:
      if (n < 10)
        return "only " + std::to_string(n) +
               " runs: a symmetric interval of a positive, skewed ATE can go below 0; use "
               "interval: log-t";
      break;
    case IntervalKind::log_t:
      if (n < 3) return "only 2 runs: the interval is very wide";
      break;
    case IntervalKind::bootstrap:
      if (n < 10)
        return "only " + std::to_string(n) +
               " runs: a bootstrap interval under-covers with so few runs; use interval: log-t";
      break;
  }
  return "";
}

ConfidenceInterval mean_confidence_interval(std::span<const double> values, double level,
                                            IntervalKind kind) {
  ConfidenceInterval ci;
  ci.n = values.size();
  ci.mean = mean(values);
  const bool positive = std::all_of(values.begin(), values.end(), [](double v) { return v > 0.0; });
  if (values.size() >= 2 &&
      (kind == IntervalKind::bootstrap || (kind == IntervalKind::log_t && positive))) {
    const SkewedInterval s = kind == IntervalKind::log_t
                                 ? log_t_interval(values, level)
                                 : bca_bootstrap_mean_interval(values, level);
    ci.mean = s.centre;
    ci.lower = s.lower;
    ci.upper = s.upper;
    ci.half_width = 0.5 * (s.upper - s.lower);
    return ci;
  }
  if (kind == IntervalKind::log_t || kind == IntervalKind::bootstrap)
    kind = IntervalKind::student_t;
  if (values.size() >= 2) {
    ci.half_width = interval_quantile(values.size(), level, kind) * std_sample(values) /
                    std::sqrt(static_cast<double>(values.size()));
  }
  ci.lower = ci.mean - ci.half_width;
  ci.upper = ci.mean + ci.half_width;
  return ci;
}

std::vector<double> average_ranks(std::span<const double> values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> ranks(values.size());
  std::size_t i = 0;
  while (i < order.size()) {
    std::size_t j = i;
    while (j + 1 < order.size() && values[order[j + 1]] == values[order[i]]) ++j;
    // Positions i..j (0-based) hold ranks i+1..j+1; ties share their average.
    const double rank = 0.5 * static_cast<double>(i + j) + 1.0;
    for (std::size_t k = i; k <= j; ++k) ranks[order[k]] = rank;
    i = j + 1;
  }
  return ranks;
}

double pearson(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size()) throw std::invalid_argument("pearson: x and y differ in length");
  if (x.size() < 2) return 0.0;
  const double mx = mean(x);
  const double my = mean(y);
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (sxx == 0.0 || syy == 0.0) return 0.0;  // a constant series correlates with nothing
  return sxy / std::sqrt(sxx * syy);
}

double spearman(std::span<const double> x, std::span<const double> y) {
  const auto rx = average_ranks(x);
  const auto ry = average_ranks(y);
  return pearson(rx, ry);
}

}  // namespace slamtune
