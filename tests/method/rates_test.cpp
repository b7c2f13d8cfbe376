#include "method/rates.hpp"

#include <gtest/gtest.h>

#include <string>

#include "method/score_tables.hpp"

namespace slamtune::method {
namespace {

const std::string kData = SLAMTUNE_METHOD_TEST_DATA;

class ThesisGenerations : public ::testing::Test {
 protected:
  void SetUp() override {
    references = read_default_intervals(kData + "/thesis_default_ci.csv");
    scores = read_and_score_candidates(kData + "/thesis_generations.csv", references);
  }
  std::vector<DefaultInterval> references;
  std::vector<CandidateScore> scores;
};

TEST_F(ThesisGenerations, ReadsTenSequencesAndThreeConfigs) {
  ASSERT_EQ(references.size(), 10u);
  EXPECT_EQ(references[7].sequence, "08");
  EXPECT_DOUBLE_EQ(references[7].lower, 3.3144);
  ASSERT_EQ(scores.size(), 3u);
  EXPECT_EQ(scores[2].name, "Gen3");
}

TEST_F(ThesisGenerations, Gen1RatesMatchTheThesis) {
  const auto& r = scores[0].rates;
  EXPECT_DOUBLE_EQ(r.optimal, 50.0);
  EXPECT_DOUBLE_EQ(r.proximal, 20.0);
  EXPECT_DOUBLE_EQ(r.under_performing, 30.0);
  EXPECT_DOUBLE_EQ(r.success, 70.0);
  EXPECT_DOUBLE_EQ(r.failure, 0.0);
}

TEST_F(ThesisGenerations, Gen2RatesMatchTheThesis) {
  const auto& r = scores[1].rates;
  EXPECT_DOUBLE_EQ(r.optimal, 50.0);
  EXPECT_DOUBLE_EQ(r.proximal, 0.0);
  EXPECT_DOUBLE_EQ(r.under_performing, 50.0);
  EXPECT_DOUBLE_EQ(r.failure, 0.0);
}

TEST_F(ThesisGenerations, Gen3CountsItsTwoFailuresApart) {
  const auto& r = scores[2].rates;
  EXPECT_DOUBLE_EQ(r.optimal, 40.0);
  EXPECT_DOUBLE_EQ(r.proximal, 0.0);
  EXPECT_DOUBLE_EQ(r.under_performing, 40.0);
  EXPECT_DOUBLE_EQ(r.failure, 20.0);
  EXPECT_EQ(scores[2].verdicts[1], Verdict::failed);
  EXPECT_EQ(scores[2].verdicts[7], Verdict::failed);
}

TEST_F(ThesisGenerations, ErrorReductionIsZeroInsideTheCiAndAbsentForFailures) {
  // Gen1 on 00m: x_d is the CI midpoint 0.9665; 100 (0.9665 - 0.8999) / 0.9665.
  ASSERT_TRUE(scores[0].error_reductions[0]);
  EXPECT_NEAR(*scores[0].error_reductions[0], 100.0 * (0.9665 - 0.8999) / 0.9665, 1e-9);
  // Gen1 on 03m (0.2572 inside 0.2539..0.2623) is proximal: 0.00.
  ASSERT_TRUE(scores[0].error_reductions[3]);
  EXPECT_DOUBLE_EQ(*scores[0].error_reductions[3], 0.0);
  // Gen1 on 09 under-performs: negative reduction.
  EXPECT_LT(*scores[0].error_reductions[8], 0.0);
  EXPECT_FALSE(scores[2].error_reductions[1].has_value());
}

TEST(Classify, IntervalCandidatesUseTheirOwnBounds) {
  DefaultInterval d{"s", 1.0, 0.9, 1.1, 50, 0};
  EXPECT_EQ(classify(Measurement::with_interval(0.8, 0.7, 0.89), d), Verdict::optimal);
  // Mean below l_d but its CI reaches into the default's: proximal, not optimal.
  EXPECT_EQ(classify(Measurement::with_interval(0.85, 0.75, 0.95), d), Verdict::proximal);
  EXPECT_EQ(classify(Measurement::with_interval(1.3, 1.11, 1.5), d), Verdict::under_performing);
  EXPECT_EQ(classify(Measurement::single(0.9), d), Verdict::proximal);  // ate == l_d
  EXPECT_EQ(classify(Measurement::single(1.1), d), Verdict::proximal);  // ate == u_d
  EXPECT_EQ(classify(Measurement::failure(), d), Verdict::failed);
  EXPECT_DOUBLE_EQ(*error_reduction(Measurement::single(0.5), d), 50.0);
}

TEST(Rates, EmptyVerdictsGiveZeroes) {
  const auto r = rates_of({});
  EXPECT_EQ(r.sequences, 0u);
  EXPECT_DOUBLE_EQ(r.success, 0.0);
}

}  // namespace
}  // namespace slamtune::method
