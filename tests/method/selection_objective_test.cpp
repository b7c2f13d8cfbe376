#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "method/default_interval.hpp"
#include "method/objective.hpp"
#include "method/study_results.hpp"
#include "studyfile/study_file.hpp"

namespace slamtune::method {
namespace {

// A train step on one sequence, "s": trial k has the config x = values[k] and the mean ATE
// ates[k] (nullopt: a run failed), the optimiser's id k.
TrainResult one_sequence_step(const std::vector<double>& values,
                              const std::vector<std::optional<double>>& ates) {
  TrainResult train;
  train.name = "rs";
  train.sequences = {"s"};
  for (std::size_t k = 0; k < values.size(); ++k) {
    TrainTrialView trial;
    trial.optimizer_id = static_cast<std::int64_t>(k);
    trial.config = Config{{"x", values[k]}};
    trial.objective = ates[k];
    trial.finished = true;
    train.trials.push_back(trial);
    train.sequence_means.push_back(ates[k]);
  }
  return train;
}

// The default's lower bound l_d on "s".
BaselineResult baseline_with_lower_bound(double lower) {
  BaselineResult baseline;
  baseline.sequences["s"].summary.interval.lower = lower;
  return baseline;
}

// The optimiser ids of the chosen configs' best trials, in the selection's order.
std::vector<std::int64_t> chosen(const std::vector<SelectedConfig>& selection) {
  std::vector<std::int64_t> ids;
  for (const auto& s : selection) ids.push_back(s.optimizer_id);
  return ids;
}

std::vector<SelectedConfig> select(
    const TrainResult& train, double lower, std::size_t top,
    studyfile::SelectFallback fallback = studyfile::SelectFallback::none) {
  studyfile::SelectStep step;
  step.top = top;
  step.fallback = fallback;
  return select_configs(studyfile::StudyFile{}, step, baseline_with_lower_bound(lower), {train});
}

// Eq. 4.1: a config passes when its training ATE c <= l_d and no run failed; best first, each
// config once, at its best trial; top k keeps the first k.
TEST(Selection, KeepsConfigsAtOrBelowTheLowerBoundBestFirst) {
  // Configs 1..5; config 2 is trained twice (trials 1 and 5), its best trial is 5.
  const auto train =
      one_sequence_step({1, 2, 3, 4, 5, 2}, {0.30, 0.20, std::nullopt, 0.25, 0.26, 0.19});
  const auto all = select(train, 0.25, 0);
  // Config 2 (best 0.19, once) and config 4 (== l_d passes, eq. 4.1 is <=).
  EXPECT_EQ(chosen(all), (std::vector<std::int64_t>{5, 3}));
  EXPECT_DOUBLE_EQ(all[0].objective, 0.19);
  EXPECT_TRUE(all[0].passed);
  EXPECT_EQ(all[0].from, "rs");
  EXPECT_EQ(chosen(select(train, 0.25, 1)), (std::vector<std::int64_t>{5}));
  EXPECT_TRUE(select(train, 0.1, 0).empty());
  // Nothing passes: `fallback: best` tests the best configs that ran without failure (3 by
  // default), marked as not passed; the failed trial is never one of them.
  const auto fallback = select(train, 0.1, 0, studyfile::SelectFallback::best);
  EXPECT_EQ(chosen(fallback), (std::vector<std::int64_t>{5, 3, 4}));
  for (const auto& s : fallback) EXPECT_FALSE(s.passed);
}

// Equal ATEs keep the order their configs were first met in, with or without a top k, and a
// config met again keeps its first place at its better ATE.
TEST(Selection, TiesKeepTheOrderFirstMetAndTopKCutsAfterIt) {
  // Configs z=1, y=2, x=3, w=4, z again, v=5.
  const auto train = one_sequence_step({1, 2, 3, 4, 1, 5}, {0.2, 0.1, 0.2, 0.2, 0.1, 0.05});
  const auto all = select(train, 1.0, 0);
  EXPECT_EQ(chosen(all), (std::vector<std::int64_t>{5, 4, 1, 2, 3}));
  const auto top = select(train, 1.0, 4);
  EXPECT_EQ(chosen(top), (std::vector<std::int64_t>{5, 4, 1, 2}));
  EXPECT_DOUBLE_EQ(top[1].objective, 0.1);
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
