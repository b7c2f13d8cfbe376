#include "core/significance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace slamtune {
namespace {

const std::vector<double> kTable32Ate = {0.1969, 0.2186, 0.1915, 0.2105, 0.2309, 0.1952, 0.1886,
                                         0.1762, 0.1845, 0.1832, 0.1999, 0.1857, 0.2155, 0.2001,
                                         0.1929, 0.1882, 0.2012, 0.2675, 0.2916, 0.2495, 0.1933};

std::vector<double> table32_features() {
  std::vector<double> x;
  for (int v = 1000; v <= 3000; v += 100) x.push_back(v);
  return x;
}

TEST(SpearmanTest, Table32IsNotSignificantByTApproximation) {
  const auto result = spearman_test(table32_features(), kTable32Ate);
  EXPECT_NEAR(result.rho, 0.2181818, 1e-7);
  EXPECT_EQ(result.method, PValueMethod::t_approximation);
  EXPECT_EQ(result.n, 21u);
  // t = 0.974510 with 19 degrees of freedom; p from an independent numerical integration.
  EXPECT_NEAR(result.p_value, 0.3420480, 1e-6);
}

TEST(SpearmanTest, ExactPermutationOfPerfectOrderIsTwoOverNFactorial) {
  const std::vector<double> x = {1, 2, 3, 4, 5};
  const std::vector<double> y = {2, 4, 6, 8, 10};
  const auto result = spearman_test(x, y);
  EXPECT_DOUBLE_EQ(result.rho, 1.0);
  EXPECT_EQ(result.method, PValueMethod::exact_permutation);
  // Only the identity and the reversal reach |rho| = 1 among 5! = 120 orderings.
  EXPECT_NEAR(result.p_value, 2.0 / 120.0, 1e-15);
}

TEST(SpearmanTest, ExactPermutationCountsAllOrderingsAtLeastAsExtreme) {
  // n = 4, y ranks (1,2,4,3): sum d^2 = 2, rho = 0.8. Orderings of 1..4 with sum d^2 <= 2
  // or >= 18 (|rho| >= 0.8): sum d^2 in {0, 2, 2, 2} and {20, 18, 18, 18} -> 8 of 24.
  const std::vector<double> x = {1, 2, 3, 4};
  const std::vector<double> y = {1, 2, 4, 3};
  const auto result = spearman_test(x, y);
  EXPECT_NEAR(result.rho, 0.8, 1e-12);
  EXPECT_NEAR(result.p_value, 8.0 / 24.0, 1e-15);
}

TEST(SpearmanTest, ExactWithTiesUsesTheConditionalDistribution) {
  // y has a tie; p must lie in (0, 1] and the largest |rho| reachable gives the smallest p.
  const std::vector<double> x = {1, 2, 3, 4, 5, 6};
  const std::vector<double> y = {1, 1, 2, 3, 4, 5};
  const auto result = spearman_test(x, y);
  EXPECT_GT(result.rho, 0.98);
  EXPECT_GT(result.p_value, 0.0);
  EXPECT_LT(result.p_value, 0.01);
}

TEST(SpearmanTest, ConstantSeriesHasNoDefinedTest) {
  const std::vector<double> x = {1, 2, 3, 4};
  const std::vector<double> y = {5, 5, 5, 5};
  const auto result = spearman_test(x, y);
  EXPECT_EQ(result.method, PValueMethod::undefined);
  EXPECT_DOUBLE_EQ(result.p_value, 1.0);
  EXPECT_THROW(spearman_test(x, std::vector<double>{1, 2}), std::invalid_argument);
}

TEST(BootstrapSpearman, IsSeededAndCoversTheEstimate) {
  const auto x = table32_features();
  const auto a = bootstrap_spearman_interval(x, kTable32Ate, 1000, 0.95, 7);
  const auto b = bootstrap_spearman_interval(x, kTable32Ate, 1000, 0.95, 7);
  const auto c = bootstrap_spearman_interval(x, kTable32Ate, 1000, 0.95, 8);
  EXPECT_DOUBLE_EQ(a.lower, b.lower);
  EXPECT_DOUBLE_EQ(a.upper, b.upper);
  EXPECT_NE(a.lower, c.lower);
  EXPECT_LT(a.lower, 0.2181818);
  EXPECT_GT(a.upper, 0.2181818);
  // Not significant: the interval of a weak rho on 21 points spans zero.
  EXPECT_LT(a.lower, 0.0);
  EXPECT_EQ(a.resamples, 1000u);
}

TEST(BootstrapSpearman, PerfectOrderGivesADegenerateIntervalAtOne) {
  std::vector<double> x, y;
  for (int i = 0; i < 12; ++i) {
    x.push_back(i);
    y.push_back(i * i);
  }
  const auto interval = bootstrap_spearman_interval(x, y, 500, 0.9, 3);
  EXPECT_DOUBLE_EQ(interval.upper, 1.0);
  EXPECT_DOUBLE_EQ(interval.lower, 1.0);
}

TEST(WelchTest, MatchesTheTextbookExample) {
  // Welch (1947)-style example used by Wikipedia: t = -2.46, df = 24.99, p = 0.021.
  const std::vector<double> a = {27.5, 21.0, 19.0, 23.6, 17.0, 17.9, 16.9, 20.1,
                                 21.9, 22.6, 23.1, 19.6, 19.0, 21.7, 21.4};
  const std::vector<double> b = {27.1, 22.0, 20.8, 23.4, 23.4, 23.5, 25.8, 22.0,
                                 24.8, 20.2, 21.9, 22.1, 22.9, 20.5, 24.4};
  const auto result = welch_t_test(a, b);
  EXPECT_NEAR(result.t, -2.4553564, 1e-6);
  EXPECT_NEAR(result.degrees_of_freedom, 24.9885293, 1e-6);
  EXPECT_NEAR(result.p_value, 0.0213780, 1e-6);
  EXPECT_THROW(welch_t_test(std::vector<double>{1.0}, b), std::invalid_argument);
}

TEST(WelchTest, IdenticalConstantSamplesAreNotDifferent) {
  const std::vector<double> a = {1.0, 1.0, 1.0};
  const auto same = welch_t_test(a, a);
  EXPECT_DOUBLE_EQ(same.p_value, 1.0);
  const std::vector<double> b = {2.0, 2.0};
  EXPECT_DOUBLE_EQ(welch_t_test(a, b).p_value, 0.0);
}

}  // namespace
}  // namespace slamtune
