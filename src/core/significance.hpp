#pragma once
// Significance of the statistics the methodology reports: is a Spearman rho distinguishable from
// no influence at all, how wide is its uncertainty, and is a candidate's gain over the default
// real. The thesis ranked parameters by rho alone; with 5 repeats per value most of that rho is
// noise, so every rho slamtune prints carries a p-value and a bootstrap interval.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace slamtune {

enum class PValueMethod { exact_permutation, t_approximation, undefined };
std::string to_string(PValueMethod method);

struct SpearmanTest {
  double rho = 0.0;
  double p_value = 1.0;  // two-sided, H0: no monotone association
  PValueMethod method = PValueMethod::undefined;
  std::size_t n = 0;
};

// Largest n for which the p-value enumerates all n! permutations of one series' ranks.
inline constexpr std::size_t kExactSpearmanMaxN = 10;

// rho with a two-sided p-value: exact permutation distribution for n <= 10 (ties kept as average
// ranks, so the distribution is the conditional one given the observed ties), otherwise the
// t-approximation t = rho sqrt((n-2)/(1-rho^2)) with n-2 degrees of freedom.
// n < 3 or a constant series gives rho 0, p 1, method undefined.
SpearmanTest spearman_test(std::span<const double> x, std::span<const double> y);

struct BootstrapInterval {
  double lower = 0.0;
  double upper = 0.0;
  double level = 0.95;
  std::size_t resamples = 0;
};

// Percentile bootstrap interval of Spearman's rho: resample (x, y) pairs with replacement.
// Deterministic for a seed. Resamples whose x or y is constant give rho 0 (as spearman()).
BootstrapInterval bootstrap_spearman_interval(std::span<const double> x, std::span<const double> y,
                                              std::size_t resamples = 2000, double level = 0.95,
                                              std::uint64_t seed = 1);

struct WelchTest {
  double mean_difference = 0.0;  // mean(a) - mean(b)
  double t = 0.0;
  double degrees_of_freedom = 0.0;
  double p_value = 1.0;  // two-sided
};

// Welch's unequal-variance t-test of mean(a) == mean(b): "is the candidate's gain real".
// Needs at least 2 values on each side; both variances 0 gives p 1 when means agree, else 0.
WelchTest welch_t_test(std::span<const double> a, std::span<const double> b);

}  // namespace slamtune
