#pragma once
// Summary statistics shared by every layer: means, spreads, confidence intervals, ranks.
// Student-t quantiles come from Boost.Math; nothing here hand-rolls a distribution.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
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

// student_t and normal_z: mean +- q s / sqrt(n) (the thesis's rule is student_t). log_t and
// bootstrap respect that an ATE is positive and skewed (core/skewed_intervals.hpp): log_t is an
// interval of the geometric mean, reported as the centre; bootstrap is BCa of the mean.
enum class IntervalKind { student_t, normal_z, log_t, bootstrap };
std::string to_string(IntervalKind kind);  // "t", "z", "log-t", "bootstrap"
// "t", "z", "log-t" (or log_t), "bootstrap" (or bca); nullopt for anything else.
std::optional<IntervalKind> parse_interval_kind(std::string_view word);
// A warning when n runs are too few for the rule's interval to mean much; "" otherwise.
std::string interval_warning(std::size_t n, IntervalKind kind);

struct ConfidenceInterval {
  double mean = 0.0;
  double half_width = 0.0;
  double lower = 0.0;
  double upper = 0.0;
  std::size_t n = 0;
};
// Two-sided interval: mean +- q * s / sqrt(n), q = t(1 - (1-level)/2, n-1) or z; for log_t and
// bootstrap the interval above (mean = its centre, half_width = (upper - lower) / 2). With
// n < 2 the half-width is 0 (no spread can be estimated); callers report n beside it. log_t
// with a value <= 0 falls back to student_t (a log needs positive values).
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
