#pragma once
// Confidence intervals for a positive, right-skewed quantity (an ATE) from few runs, where a
// Student-t interval of the mean goes below zero and is too symmetric (issue seen with
// ORB-SLAM2: 3 runs gave [-0.008, 0.137] m):
// - log-t: a Student-t interval of log(x), transformed back: an interval of the geometric mean
//   (the median of a log-normal ATE), always positive, wider above than below. Exact coverage
//   when log(ATE) is normal.
// - BCa bootstrap of the mean (Efron 1987): percentile interval corrected for the bootstrap
//   distribution's bias (z0) and skew (acceleration a, from the jackknife). Positive for
//   positive data; needs enough runs to resample (it under-covers below about 10).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace slamtune {

struct SkewedInterval {
  double centre = 0.0;  // geometric mean (log-t) or mean (bootstrap)
  double lower = 0.0;
  double upper = 0.0;
};

// Needs n >= 2 values, all > 0 (std::invalid_argument otherwise).
SkewedInterval log_t_interval(std::span<const double> values, double level = 0.95);

// Needs n >= 2 values. Deterministic for a seed.
SkewedInterval bca_bootstrap_mean_interval(std::span<const double> values, double level = 0.95,
                                           std::size_t resamples = 2000, std::uint64_t seed = 1);

}  // namespace slamtune
