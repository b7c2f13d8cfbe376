#include "core/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace slamtune {
namespace {

// Thesis Table 3.2: ORBextractor.nFeatures 1000..3000 step 100 against mean ATE.
const std::vector<double> kTable32Ate = {0.1969, 0.2186, 0.1915, 0.2105, 0.2309, 0.1952, 0.1886,
                                         0.1762, 0.1845, 0.1832, 0.1999, 0.1857, 0.2155, 0.2001,
                                         0.1929, 0.1882, 0.2012, 0.2675, 0.2916, 0.2495, 0.1933};

std::vector<double> table32_features() {
  std::vector<double> x;
  for (int v = 1000; v <= 3000; v += 100) x.push_back(v);
  return x;
}

TEST(Spearman, ReproducesThesisTable32) {
  const auto x = table32_features();
  ASSERT_EQ(x.size(), kTable32Ate.size());
  EXPECT_NEAR(spearman(x, kTable32Ate), 0.2181818, 1e-7);
  // The closed form agrees: sum d^2 = 1204 for n = 21.
  const auto rx = average_ranks(x);
  const auto ry = average_ranks(kTable32Ate);
  double sum_d2 = 0.0;
  for (std::size_t i = 0; i < rx.size(); ++i) sum_d2 += (rx[i] - ry[i]) * (rx[i] - ry[i]);
  EXPECT_DOUBLE_EQ(sum_d2, 1204.0);
}

TEST(AverageRanks, TiesShareTheirAverageRank) {
  const std::vector<double> v = {10, 20, 20, 5, 20};
  const auto r = average_ranks(v);
  EXPECT_DOUBLE_EQ(r[3], 1.0);
  EXPECT_DOUBLE_EQ(r[0], 2.0);
  EXPECT_DOUBLE_EQ(r[1], 4.0);
  EXPECT_DOUBLE_EQ(r[2], 4.0);
  EXPECT_DOUBLE_EQ(r[4], 4.0);
}

TEST(Spearman, MonotoneIsOneAndReversedIsMinusOne) {
  const std::vector<double> x = {1, 2, 3, 4, 5};
  const std::vector<double> y = {1, 4, 9, 16, 25};
  const std::vector<double> z = {9, 7, 5, 3, 1};
  EXPECT_DOUBLE_EQ(spearman(x, y), 1.0);
  EXPECT_DOUBLE_EQ(spearman(x, z), -1.0);
}

TEST(ConfidenceInterval, StudentTMatchesTables) {
  // t(0.975, 9) = 2.262157; s of 1..10 = 3.0276504.
  std::vector<double> v;
  for (int i = 1; i <= 10; ++i) v.push_back(i);
  const auto ci = mean_confidence_interval(v);
  EXPECT_DOUBLE_EQ(ci.mean, 5.5);
  EXPECT_NEAR(ci.half_width, 2.2621571628 * 3.0276503541 / std::sqrt(10.0), 1e-9);
  EXPECT_NEAR(interval_quantile(100, 0.95, IntervalKind::student_t), 1.9842169516, 1e-9);
  EXPECT_NEAR(interval_quantile(100, 0.95, IntervalKind::normal_z), 1.9599639845, 1e-9);
}

TEST(Summary, PopulationAndSampleSpread) {
  const std::vector<double> v = {2, 4, 4, 4, 5, 5, 7, 9};
  EXPECT_DOUBLE_EQ(std_population(v), 2.0);
  EXPECT_NEAR(std_sample(v), 2.1380899353, 1e-9);
  EXPECT_DOUBLE_EQ(median(v), 4.5);
  const std::vector<double> odd = {3, 1, 2};
  EXPECT_DOUBLE_EQ(median(odd), 2.0);
}

}  // namespace
}  // namespace slamtune
