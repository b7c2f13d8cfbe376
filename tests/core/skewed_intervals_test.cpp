#include "core/skewed_intervals.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/random.hpp"
#include "core/statistics.hpp"

namespace slamtune {
namespace {

TEST(LogTInterval, IsTheStudentTIntervalOfTheLogsTransformedBack) {
  // logs 0, 1, 2: mean 1, sd 1; with 2 degrees of freedom t(p) = sqrt(2 / (4 p (1 - p)) - 2),
  // 4.302653 at p = 0.975 -> 1 +- 2.484138.
  const std::vector<double> v = {1.0, std::exp(1.0), std::exp(2.0)};
  const auto ci = log_t_interval(v);
  const double half = std::sqrt(2.0 / (4.0 * 0.975 * 0.025) - 2.0) / std::sqrt(3.0);
  EXPECT_NEAR(ci.centre, std::exp(1.0), 1e-12);
  EXPECT_NEAR(ci.lower, std::exp(1.0 - half), 1e-9);
  EXPECT_NEAR(ci.upper, std::exp(1.0 + half), 1e-9);
  EXPECT_THROW(log_t_interval(std::vector<double>{1.0, 0.0}), std::invalid_argument);
}

// Issue 19's case: three ORB-SLAM2 runs whose Student-t interval goes below zero. Under the log
// rule l_d is positive (eq. 4.1 can be met) and the interval is wider above than below.
TEST(LogTInterval, ABaselineOfThreeRunsGivesAPositiveLowerBound) {
  const std::vector<double> runs = {0.031, 0.052, 0.112};
  const auto t = mean_confidence_interval(runs, 0.95, IntervalKind::student_t);
  const auto log_t = mean_confidence_interval(runs, 0.95, IntervalKind::log_t);
  EXPECT_LT(t.lower, 0.0);
  EXPECT_GT(log_t.lower, 0.0);
  EXPECT_GT(log_t.upper - log_t.mean, log_t.mean - log_t.lower);
  EXPECT_NE(interval_warning(3, IntervalKind::student_t), "");
  EXPECT_EQ(interval_warning(3, IntervalKind::log_t), "");
}

TEST(BcaBootstrap, IsPositiveDeterministicAndContainsTheMean) {
  const std::vector<double> runs = {0.08, 0.09, 0.11, 0.10, 0.35, 0.12, 0.095, 0.105, 0.13, 0.09};
  const auto a = bca_bootstrap_mean_interval(runs, 0.95, 2000, 3);
  const auto b = bca_bootstrap_mean_interval(runs, 0.95, 2000, 3);
  EXPECT_EQ(a.lower, b.lower);
  EXPECT_EQ(a.upper, b.upper);
  EXPECT_GT(a.lower, 0.0);
  EXPECT_LT(a.lower, mean(runs));
  EXPECT_GT(a.upper, mean(runs));
  // The outlier skews the bootstrap distribution: the interval reaches further above.
  EXPECT_GT(a.upper - mean(runs), mean(runs) - a.lower);
}

// Coverage by simulation (issue 19): log-normal ATEs, sigma 0.3 and 0.5, n = 3, 5, 10, 30;
// the nominal 95 % log-t interval must cover its parameter (the median, exp(mu)) in 93-97 % of
// 10,000 draws. bench/interval_coverage prints every rule's figures (t and BCa too).
TEST(IntervalCoverage, LogTCoversTheMedianOfLogNormalAtesAtNominalLevel) {
  Rng rng(2026);
  for (const double sigma : {0.3, 0.5}) {
    std::normal_distribution<double> normal(std::log(0.1), sigma);
    for (const std::size_t n : {3u, 5u, 10u, 30u}) {
      std::size_t covered = 0;
      constexpr std::size_t kDraws = 10000;
      std::vector<double> v(n);
      for (std::size_t d = 0; d < kDraws; ++d) {
        for (double& x : v) x = std::exp(normal(rng));
        const auto ci = log_t_interval(v);
        covered += ci.lower <= 0.1 && 0.1 <= ci.upper;
      }
      const double coverage = static_cast<double>(covered) / kDraws;
      EXPECT_GE(coverage, 0.93) << "sigma " << sigma << " n " << n;
      EXPECT_LE(coverage, 0.97) << "sigma " << sigma << " n " << n;
    }
  }
}

}  // namespace
}  // namespace slamtune
