#pragma once
// Summary statistics shared by every layer: means, spreads, confidence intervals, ranks.
// Student-t quantiles come from Boost.Math; nothing here hand-rolls a distribution.

#include <cstddef>
#include <span>
#include <vector>

namespace slamtune {

struct Summary {
  std::size_t n = 0;
  double mean = 0.0;
  double std_sample = 0.0;  // ddof 1 (0 when n < 2)
  double min = 0.0;
  double max = 0.0;
};
Summary summarize(std::span<const double> values);

double mean(std::span<const double> values);
// Population standard deviation (ddof 0), as evo and numpy.std report.
double std_population(std::span<const double> values);
// Sample standard deviation (ddof 1).
double std_sample(std::span<const double> values);
// Median of a copy (values are not reordered).
double median(std::span<const double> values);

enum class IntervalKind { student_t, normal_z };

struct ConfidenceInterval {
  double mean = 0.0;
  double half_width = 0.0;
  double lower = 0.0;
  double upper = 0.0;
  std::size_t n = 0;
};
// Two-sided interval of the mean: mean +- q * s / sqrt(n), q = t(1 - (1-level)/2, n-1) or z.
// With n < 2 the half-width is 0 (no spread can be estimated); callers report n beside it.
ConfidenceInterval mean_confidence_interval(std::span<const double> values, double level = 0.95,
                                            IntervalKind kind = IntervalKind::student_t);
// The quantile q used above, for reporting.
double interval_quantile(std::size_t n, double level, IntervalKind kind);

// 1-based ranks, ties get the average of the ranks they span (Excel RANK.AVG ascending).
std::vector<double> average_ranks(std::span<const double> values);
double pearson(std::span<const double> x, std::span<const double> y);
// Spearman's rho: Pearson correlation of the average ranks (equals 1 - 6 sum d^2 / (n(n^2-1))
// when there are no ties).
double spearman(std::span<const double> x, std::span<const double> y);

}  // namespace slamtune
