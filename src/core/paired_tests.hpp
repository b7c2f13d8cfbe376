#pragma once
// Tests for paired runs: a candidate config and the default run on the same sequences with the
// same seeds, so each pair shares the noise of its seed and only the config differs. Selection
// asks "does the candidate beat the default" of many candidates at once, so p-values come with
// Holm's step-down correction for the number of candidates.
//
// The paired quantity is the log ratio d = log(ATE_default / ATE_candidate): scale-free (a
// sequence with a 10x larger ATE does not outweigh the others), and the natural scale of a
// positive, right-skewed error. d > 0 means the candidate is better. A run that failed is worse
// than any number: a failed candidate run against a successful default run is d = -inf, the
// reverse +inf, both failed 0.

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace slamtune {

struct WilcoxonTest {
  std::size_t n = 0;       // non-zero differences (zeros carry no sign and are dropped)
  double w_plus = 0.0;     // sum of the ranks of the positive differences
  double p_greater = 1.0;  // one-sided: differences tend to be > 0
  double p_less = 1.0;     // one-sided: differences tend to be < 0
  double p_two_sided = 1.0;
  bool exact = false;  // exact permutation distribution (else normal approximation)
};

// Largest n for which the p-values come from the exact distribution of W+ given the observed
// ranks (ties as average ranks): all 2^n sign assignments, counted by dynamic programming.
inline constexpr std::size_t kExactWilcoxonMaxN = 400;

// Wilcoxon's signed-rank test of "the differences are symmetric about 0". Infinite differences
// (failures) take the largest ranks. NaN is std::invalid_argument. With no non-zero difference
// every p-value is 1.
WilcoxonTest wilcoxon_signed_rank(std::span<const double> differences);

// The smallest one-sided p-value n non-zero, untied differences can give (2^-n): a race or a
// test with fewer pairs cannot reach a threshold below it, whatever the data.
double wilcoxon_smallest_p(std::size_t n);

// Holm's step-down adjustment: adjusted p_(i) = max over j <= i of min(1, (m - j + 1) p_(j)),
// p sorted ascending, returned in the input order. Rejecting where adjusted p < alpha keeps the
// family-wise error rate <= alpha.
std::vector<double> holm_adjust(std::span<const double> p_values);

// Paired log ratios of two equally long lists of runs (nullopt = the run failed).
std::vector<double> paired_log_ratios(std::span<const std::optional<double>> default_runs,
                                      std::span<const std::optional<double>> candidate_runs);

// Error reduction of a candidate against the default from paired log ratios: a Student-t
// interval of the mean log ratio, transformed back (reduction = 100 (1 - exp(-d))), and the
// two-sided p-value of "mean log ratio = 0". Needs >= 2 finite ratios; infinite ones (failures)
// make the reduction undefined (nullopt).
struct PairedReduction {
  std::size_t n = 0;
  double reduction_percent = 0.0;  // from the mean log ratio (geometric-mean ratio)
  double lower_percent = 0.0;      // 95 % (or `level`) interval
  double upper_percent = 0.0;
  double p_value = 1.0;
};
std::optional<PairedReduction> paired_reduction(std::span<const double> log_ratios,
                                                double level = 0.95);

}  // namespace slamtune
