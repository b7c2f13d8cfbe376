#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "method/default_interval.hpp"
#include "method/objective.hpp"
#include "method/selection.hpp"

namespace slamtune::method {
namespace {

TEST(Selection, KeepsRunsAtOrBelowTheLowerBoundBestFirst) {
  const std::vector<TrainedCandidate> trained = {{"a", 0.30}, {"b", 0.20}, {"c", std::nullopt},
                                                 {"d", 0.25}, {"e", 0.26}, {"b", 0.19}};
  const auto all = select_candidates(trained, {0.25, 0});
  ASSERT_EQ(all.size(), 2u);  // b (best 0.19, once) and d (== l_d passes, eq. 4.1 is <=)
  EXPECT_EQ(all[0].id, "b");
  EXPECT_DOUBLE_EQ(*all[0].ate, 0.19);
  EXPECT_EQ(all[1].id, "d");
  const auto top = select_candidates(trained, {0.25, 1});
  ASSERT_EQ(top.size(), 1u);
  EXPECT_EQ(top[0].id, "b");
  EXPECT_TRUE(select_candidates(trained, {0.1, 0}).empty());
}

// Equal ATEs keep the order the ids were first met in, with or without a top k, and an id met
// again keeps its first place at its better ATE.
TEST(Selection, TiesKeepTheOrderFirstMetAndTopKCutsAfterIt) {
  const std::vector<TrainedCandidate> trained = {{"z", 0.2}, {"y", 0.1}, {"x", 0.2},
                                                 {"w", 0.2}, {"z", 0.1}, {"v", 0.05}};
  const auto all = select_candidates(trained, {1.0, 0});
  std::vector<std::string> ids;
  for (const auto& c : all) ids.push_back(c.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"v", "z", "y", "x", "w"}));
  const auto top = select_candidates(trained, {1.0, 4});
  ids.clear();
  for (const auto& c : top) ids.push_back(c.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"v", "z", "y", "x"}));
  EXPECT_DOUBLE_EQ(*top[1].ate, 0.1);
}

TEST(Objective, SingleSequenceIsTheMeanAte) {
  const auto v = training_objective({{"s", {0.2, 0.4}}}, {});
  ASSERT_TRUE(v.value);
  EXPECT_DOUBLE_EQ(*v.value, 0.3);
}

TEST(Objective, SeveralSequencesAreNormalisedByTheDefault) {
  // 0.5/1.0 and 6.0/4.0: the big-scale sequence does not dominate.
  const auto v = training_objective({{"small", {0.5}}, {"big", {5.0, 7.0}}}, {1.0, 4.0});
  ASSERT_TRUE(v.value);
  EXPECT_DOUBLE_EQ(*v.value, (0.5 + 1.5) / 2.0);
  EXPECT_THROW(training_objective({{"a", {1.0}}, {"b", {1.0}}}, {}), std::invalid_argument);
}

TEST(Objective, AnyFailedRunFailsTheTrial) {
  const auto v = training_objective({{"s", {0.2, std::nullopt}}}, {});
  EXPECT_FALSE(v.value);
  EXPECT_NE(v.failure.find("s"), std::string::npos);
}

TEST(DefaultInterval, FailuresAreExcludedAndCounted) {
  const std::vector<std::optional<double>> runs = {1.0, 2.0, std::nullopt, 3.0, std::nullopt};
  const auto s = summarize_repeats("seq", runs);
  EXPECT_EQ(s.interval.runs, 3u);
  EXPECT_EQ(s.interval.failures, 2u);
  EXPECT_DOUBLE_EQ(s.interval.mean, 2.0);
  EXPECT_DOUBLE_EQ(s.std_sample, 1.0);
  // t(0.975, 2) = 4.302653.
  EXPECT_NEAR(s.half_width, 4.3026527297 / std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(s.interval.lower, 2.0 - s.half_width, 1e-12);
  const auto z = summarize_repeats("seq", runs, 0.95, IntervalKind::normal_z);
  EXPECT_NEAR(z.half_width, 1.959963985 / std::sqrt(3.0), 1e-9);
}

}  // namespace
}  // namespace slamtune::method
