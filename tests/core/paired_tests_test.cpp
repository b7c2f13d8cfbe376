#include "core/paired_tests.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "core/random.hpp"

namespace slamtune {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// R's documented example (Hollander & Wolfe, depression scale before/after):
// wilcox.test(x, y, paired = TRUE, alternative = "greater") gives V = 40, p = 0.01953; by hand,
// W+ >= 40 of 1..9 are the 10 subsets whose complement sums to <= 5, 10 / 512.
TEST(Wilcoxon, MatchesTheTextbookExampleExactly) {
  const std::vector<double> x = {1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
  const std::vector<double> y = {0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29};
  std::vector<double> d;
  for (std::size_t i = 0; i < x.size(); ++i) d.push_back(x[i] - y[i]);
  const WilcoxonTest test = wilcoxon_signed_rank(d);
  EXPECT_TRUE(test.exact);
  EXPECT_EQ(test.n, 9u);
  EXPECT_DOUBLE_EQ(test.w_plus, 40.0);
  EXPECT_NEAR(test.p_greater, 10.0 / 512.0, 1e-15);
  EXPECT_NEAR(test.p_two_sided, 20.0 / 512.0, 1e-15);
  // W+ <= 40: all but the 7 subsets whose complement sums to <= 4.
  EXPECT_NEAR(test.p_less, 1.0 - 7.0 / 512.0, 1e-15);
}

TEST(Wilcoxon, AllPositiveGivesTheSmallestPossibleP) {
  const std::vector<double> d = {0.5, 1, 2, 3, 4};
  const WilcoxonTest test = wilcoxon_signed_rank(d);
  EXPECT_DOUBLE_EQ(test.p_greater, 1.0 / 32.0);
  EXPECT_DOUBLE_EQ(test.p_greater, wilcoxon_smallest_p(5));
  EXPECT_DOUBLE_EQ(test.p_two_sided, 2.0 / 32.0);
  EXPECT_DOUBLE_EQ(test.p_less, 1.0);
}

TEST(Wilcoxon, ZerosAreDroppedAndFailuresTakeTheLargestRanks) {
  // -inf (a failed candidate run) outranks every finite difference: W+ = 1 + 2 of ranks 1..3.
  const std::vector<double> d = {0.0, 0.1, 0.2, -kInf, 0.0};
  const WilcoxonTest test = wilcoxon_signed_rank(d);
  EXPECT_EQ(test.n, 3u);
  EXPECT_DOUBLE_EQ(test.w_plus, 3.0);
  EXPECT_DOUBLE_EQ(test.p_greater, 5.0 / 8.0);  // W+ >= 3: {3},{1,2},{1,3},{2,3},{1,2,3}
  EXPECT_EQ(wilcoxon_signed_rank(std::vector<double>{0.0, 0.0}).p_two_sided, 1.0);
  EXPECT_THROW(wilcoxon_signed_rank(std::vector<double>{NAN}), std::invalid_argument);
}

TEST(Wilcoxon, TiesUseAverageRanks) {
  // |d| = 1, 1, 2: ranks 1.5, 1.5, 3. W+ = 1.5 + 3 = 4.5; doubled sums of {3,3,6}: 0,3,3,6,6,9,
  // 9,12 -> W+ >= 4.5 (doubled 9) in 3 of 8.
  const WilcoxonTest test = wilcoxon_signed_rank(std::vector<double>{1.0, -1.0, 2.0});
  EXPECT_DOUBLE_EQ(test.w_plus, 4.5);
  EXPECT_DOUBLE_EQ(test.p_greater, 3.0 / 8.0);
}

// Under H0 the exact one-sided p is (sub-)uniform: P(p <= 0.05) <= 0.05, and close to it.
TEST(Wilcoxon, ExactPValuesAreValidUnderTheNull) {
  Rng rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::size_t rejections = 0;
  constexpr std::size_t kDraws = 4000;
  for (std::size_t i = 0; i < kDraws; ++i) {
    std::vector<double> d(20);
    for (double& x : d) x = normal(rng);
    if (wilcoxon_signed_rank(d).p_greater <= 0.05) ++rejections;
  }
  const double rate = static_cast<double>(rejections) / kDraws;
  EXPECT_LT(rate, 0.06);  // 0.05 + 2.9 standard errors of 4000 draws
  EXPECT_GT(rate, 0.035);
}

TEST(Wilcoxon, TheNormalApproximationAgreesWithTheExactDistributionForLargeN) {
  Rng rng(5);
  std::normal_distribution<double> normal(0.3, 1.0);
  std::vector<double> d(kExactWilcoxonMaxN + 1);
  for (double& x : d) x = normal(rng);
  const WilcoxonTest approx = wilcoxon_signed_rank(d);
  d.pop_back();
  const WilcoxonTest exact = wilcoxon_signed_rank(d);
  EXPECT_FALSE(approx.exact);
  EXPECT_TRUE(exact.exact);
  EXPECT_NEAR(approx.p_greater, exact.p_greater, 0.01);
  EXPECT_LT(exact.p_greater, 0.05);  // a shift of 0.3 sd over 400 pairs is found
}

TEST(Holm, StepDownAdjustmentInInputOrder) {
  const std::vector<double> p = {0.01, 0.04, 0.03, 0.005};
  const auto adjusted = holm_adjust(p);
  ASSERT_EQ(adjusted.size(), 4u);
  EXPECT_DOUBLE_EQ(adjusted[3], 0.02);  // 4 x 0.005
  EXPECT_DOUBLE_EQ(adjusted[0], 0.03);  // 3 x 0.01
  EXPECT_DOUBLE_EQ(adjusted[2], 0.06);  // 2 x 0.03
  EXPECT_DOUBLE_EQ(adjusted[1], 0.06);  // 1 x 0.04, raised to the running maximum
  EXPECT_DOUBLE_EQ(holm_adjust(std::vector<double>{0.6, 0.7})[0], 1.0);
}

TEST(PairedLogRatios, FailuresAreInfinitelyWorse) {
  const std::vector<std::optional<double>> def = {2.0, 1.0, std::nullopt, std::nullopt};
  const std::vector<std::optional<double>> cand = {1.0, std::nullopt, 3.0, std::nullopt};
  const auto d = paired_log_ratios(def, cand);
  ASSERT_EQ(d.size(), 4u);
  EXPECT_DOUBLE_EQ(d[0], std::log(2.0));
  EXPECT_EQ(d[1], -kInf);
  EXPECT_EQ(d[2], kInf);
  EXPECT_EQ(d[3], 0.0);
}

TEST(PairedReduction, StudentTOnTheLogRatioTransformedBack) {
  // mean 0.2, sd 0.1, n 3: t = 3.4641 with 2 df, two-sided p = 1 - 2 * 0.46291 = 0.07418.
  const auto r = paired_reduction(std::vector<double>{0.1, 0.2, 0.3});
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->reduction_percent, 100.0 * (1.0 - std::exp(-0.2)), 1e-12);
  EXPECT_NEAR(r->p_value, 1.0 - 3.4641016151377544 / std::sqrt(14.0), 1e-9);
  // t(0.975, 2) = 4.302653: interval of the mean log ratio 0.2 +- 0.248414.
  const double half = 4.302652729911275 * 0.1 / std::sqrt(3.0);
  EXPECT_NEAR(r->lower_percent, 100.0 * (1.0 - std::exp(-(0.2 - half))), 1e-6);
  EXPECT_NEAR(r->upper_percent, 100.0 * (1.0 - std::exp(-(0.2 + half))), 1e-6);
  EXPECT_LT(r->lower_percent, 0.0);  // the interval includes "no gain"
  EXPECT_FALSE(paired_reduction(std::vector<double>{0.1, -kInf}));
  EXPECT_FALSE(paired_reduction(std::vector<double>{0.1}));
}

}  // namespace
}  // namespace slamtune
