#include "analysis/sensitivity_analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/random.hpp"
#include "method/score_tables.hpp"

namespace slamtune::method {
namespace {

TEST(Sensitivity, Table32FromTheFileGivesTheThesisRho) {
  const auto influences = analysis::analyse_sensitivity(
      read_sweep(std::string(SLAMTUNE_METHOD_TEST_DATA) + "/thesis_table32.csv"));
  ASSERT_EQ(influences.size(), 1u);
  EXPECT_NEAR(influences[0].test.rho, 0.2181818, 1e-7);
  EXPECT_EQ(influences[0].sign(), 1);
  EXPECT_FALSE(influences[0].significant);  // p = 0.342
  EXPECT_EQ(influences[0].points.size(), 21u);
}

TEST(Sensitivity, RanksByAbsoluteRhoAveragesRepeatsAndSkipsFailures) {
  std::vector<analysis::SweepObservation> runs;
  Rng rng(5);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (int v = 0; v < 21; ++v) {
    for (int r = 0; r < 5; ++r) {
      runs.push_back({"strong_down", double(v), 2.0 - 0.05 * v + noise(rng)});
      runs.push_back({"weak_up", double(v), 1.0 + 0.001 * v + noise(rng)});
      runs.push_back({"placebo", double(v), 1.0 + noise(rng)});
    }
  }
  runs.push_back({"strong_down", 99.0, std::nullopt});  // all runs at 99 failed: dropped
  analysis::SensitivityOptions options;
  options.top_k = 2;
  options.bootstrap_resamples = 500;
  const auto influences = analysis::analyse_sensitivity(runs, options);
  ASSERT_EQ(influences.size(), 3u);
  EXPECT_EQ(influences[0].parameter, "strong_down");
  EXPECT_EQ(influences[0].rank, 1u);
  EXPECT_EQ(influences[0].sign(), -1);
  EXPECT_TRUE(influences[0].significant);
  EXPECT_LT(influences[0].test.p_value, 1e-6);
  EXPECT_LT(influences[0].interval.upper, 0.0);
  EXPECT_EQ(influences[0].points.size(), 21u);
  EXPECT_EQ(influences[0].points[0].runs, 5u);
  EXPECT_TRUE(influences[1].selected);
  EXPECT_FALSE(influences[2].selected);
  for (std::size_t i = 1; i < influences.size(); ++i) {
    EXPECT_GE(std::fabs(influences[i - 1].test.rho), std::fabs(influences[i].test.rho));
  }
  for (const auto& p : influences) {
    if (p.parameter == "placebo") {
      EXPECT_FALSE(p.significant) << p.test.p_value;
    }
  }
}

TEST(Sensitivity, NoRunsIsAnError) {
  EXPECT_THROW(analysis::analyse_sensitivity({}), std::invalid_argument);
}

}  // namespace
}  // namespace slamtune::method
