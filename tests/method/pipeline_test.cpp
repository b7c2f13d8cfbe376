#include "method/pipeline.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "../target/fixture.hpp"
#include "core/input_error.hpp"
#include "core/statistics.hpp"
#include "method/trial_run_summary.hpp"
#include "model_executor.hpp"
#include "storage/storage_copy.hpp"

namespace slamtune::method {
namespace {

const std::string kStudy = R"(study: model
seed: 3
workers: 2
target: {kind: stvo}
sequences:
  train: {path: /data/train, frames: "0:100"}
  test-a: /data/test-a
  big: /data/big
space:
  a: {type: float, default: 1.0, min: 0.5, max: 2.0}
steps:
  - baseline: {sequences: [train, test-a, big], repeats: 12}
  - sensitivity: {sequence: train, repeats: 3, top: 2, placebo: placebo}
  - train: {name: rs, sequences: [train], optimizer: {kind: random}, budget: {runs: 30}}
  - select: {top: 3}
  - test: {sequences: [test-a, big], repeats: 1}
  - test: {name: full, sequences: [test-a, big], repeats: 8}
)";

exec::StudyInputs model_setup() {
  exec::StudyInputs setup;
  setup.space.add(Parameter::thesis("a", ParamType::kFloat, ParamValue{1.0}));
  setup.space.add(Parameter::thesis("b", ParamType::kFloat, ParamValue{1.0}));
  setup.placebo = Parameter::thesis("placebo", ParamType::kFloat, ParamValue{1.0});
  for (const auto* name : {"train", "test-a", "big"}) {
    setup.sequences[name] = {name, std::string("/data/") + name, 0, 100, 100};
  }
  return setup;
}

// kStudy with the train step's optimizer and budget replaced.
studyfile::StudyFile with_training(const std::string& optimizer_and_budget) {
  const std::string original = "optimizer: {kind: random}, budget: {runs: 30}";
  const std::string text =
      std::string(kStudy).replace(kStudy.find(original), original.size(), optimizer_and_budget);
  return studyfile::parse_study_file(text, "/tmp/model.yaml");
}

// kStudy training on big too; the test steps keep to test-a, the sequence training never saw.
studyfile::StudyFile training_on_train_and_big() {
  std::string text = std::string(kStudy).replace(kStudy.find("sequences: [train], optimizer"),
                                                 std::string("sequences: [train]").size(),
                                                 "sequences: [train, big]");
  for (std::size_t at; (at = text.find("sequences: [test-a, big]")) != std::string::npos;)
    text.replace(at, std::string("sequences: [test-a, big]").size(), "sequences: [test-a]");
  return studyfile::parse_study_file(text, "/tmp/model.yaml");
}

class PipelineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    file = studyfile::parse_study_file(kStudy, "/tmp/model.yaml");
    storage = storage::open_storage("sqlite::memory:");
    executor = std::make_unique<testing::ModelExecutor>(*storage);
  }
  studyfile::StudyFile file;
  std::unique_ptr<storage::Storage> storage;
  std::unique_ptr<testing::ModelExecutor> executor;
  std::ostringstream log;
};

TEST_F(PipelineTest, RunsEveryStepAndFindsTheInfluentialParameter) {
  Pipeline pipeline(file, model_setup(), *storage, *executor, log, false);
  pipeline.run();
  const auto results = collect_results(file, *storage);

  ASSERT_TRUE(results.baseline);
  const auto& train_ci = results.baseline->sequences.at("train").summary;
  EXPECT_EQ(train_ci.interval.runs, 12u);
  EXPECT_NEAR(train_ci.interval.mean, 0.1 + 0.2 * 0.09 + 0.001, 0.003);
  EXPECT_LT(train_ci.interval.lower, train_ci.interval.mean);

  ASSERT_TRUE(results.sensitivity);
  const auto& influences = results.sensitivity->influences;
  ASSERT_EQ(influences.size(), 3u);  // a, b and the placebo
  const auto find = [&](const std::string& name) {
    return *std::find_if(influences.begin(), influences.end(),
                         [&](const auto& p) { return p.parameter == name; });
  };
  EXPECT_TRUE(find("a").significant);
  // b's effect is tiny but exactly monotone, and repeat r of every value shares one seed
  // (common random numbers), so it is found too.
  EXPECT_TRUE(find("b").significant);
  EXPECT_EQ(find("b").sign(), 1);
  // a >= 1.9 crashes: 1.925 and 2.0 are absent from a's points (21 thesis values on [0.5, 2]).
  EXPECT_EQ(find("a").points.size(), 19u);
  ASSERT_TRUE(results.sensitivity->placebo_significant.has_value());
  EXPECT_FALSE(*results.sensitivity->placebo_significant);
  EXPECT_EQ(find("placebo").selected, false);
  ASSERT_EQ(results.sensitivity->selected.size(), 2u);

  ASSERT_EQ(results.trains.size(), 1u);
  const auto& train = results.trains[0];
  EXPECT_EQ(train.runs, 30u);  // budget: 30 runs (15 asks of 2)
  for (const auto& trial : train.trials) {
    EXPECT_EQ(trial.config.size(), 2u);  // the selected parameters, never the placebo
    EXPECT_FALSE(trial.config.contains("placebo"));
  }

  ASSERT_TRUE(results.selection);
  ASSERT_FALSE(results.selection->empty());
  EXPECT_LE(results.selection->size(), 3u);
  for (const auto& s : *results.selection) {
    EXPECT_LE(s.objective, train_ci.interval.lower);  // eq. 4.1
  }
  for (std::size_t i = 1; i < results.selection->size(); ++i) {
    EXPECT_LE((*results.selection)[i - 1].objective, (*results.selection)[i].objective);
  }

  ASSERT_EQ(results.tests.size(), 2u);
  const auto& quick = results.tests[0];
  ASSERT_EQ(quick.candidates.size(), results.selection->size());
  // The model's optimum is everywhere: a selected config beats the default on both sequences.
  EXPECT_DOUBLE_EQ(quick.candidates[0].score.rates.optimal, 100.0);
  const auto& full = results.tests[1];
  EXPECT_EQ(full.candidates[0].runs[0], 8u);
  EXPECT_EQ(full.candidates[0].score.measurements[0].kind, Measurement::Kind::interval);
  ASSERT_TRUE(full.candidates[0].welch_p[0]);
  EXPECT_LT(*full.candidates[0].welch_p[0], 1e-6);
  EXPECT_GT(*full.candidates[0].score.error_reductions[1], 0.0);
}

TEST_F(PipelineTest, ResumeRunsNothingTwiceAndAFreshStartIsRefused) {
  {
    Pipeline pipeline(file, model_setup(), *storage, *executor, log, false);
    pipeline.run();
  }
  const std::size_t first = executor->executed;
  EXPECT_GT(first, 100u);
  EXPECT_THROW(Pipeline(file, model_setup(), *storage, *executor, log, false), InputError);
  // Forget that the steps were done: every step replays against storage without a new run.
  for (const auto* step : {"baseline", "sensitivity", "rs", "select", "test", "full"}) {
    storage->set_study_value(1, std::string("done:") + step, nullptr);
  }
  const auto before = collect_results(file, *storage);
  Pipeline again(file, model_setup(), *storage, *executor, log, true);
  again.run();
  EXPECT_EQ(executor->executed, first);
  // Each step really ran again (a cleared marker is not "done"), from storage alone.
  for (const auto* step : {"[baseline]", "[rs]", "[full]"}) {
    const std::string line = std::string(step) + " starting";
    const std::string text = log.str();
    EXPECT_NE(text.find(line), text.rfind(line)) << step << " was not replayed";
  }
  const auto after = collect_results(file, *storage);
  ASSERT_EQ(before.trains[0].trials.size(), after.trains[0].trials.size());
  EXPECT_EQ(before.selection->front().key, after.selection->front().key);
}

TEST_F(PipelineTest, SeveralTrainingSequencesAreNormalisedByTheDefault) {
  file = training_on_train_and_big();
  Pipeline pipeline(file, model_setup(), *storage, *executor, log, false);
  pipeline.run();
  const auto results = collect_results(file, *storage);
  const auto& baseline = results.baseline->sequences;
  const auto& train = results.trains[0];
  ASSERT_EQ(train.sequences, (std::vector<std::string>{"train", "big"}));
  ASSERT_EQ(train.sequence_means.size(), 2 * train.trials.size());
  for (std::size_t t = 0; t < train.trials.size(); ++t) {
    const auto& trial = train.trials[t];
    if (!trial.objective) continue;
    const double expected =
        (*train.sequence_mean(t, 0) / baseline.at("train").summary.interval.mean +
         *train.sequence_mean(t, 1) / baseline.at("big").summary.interval.mean) /
        2.0;
    EXPECT_NEAR(*trial.objective, expected, 1e-12);
  }
}

TEST_F(PipelineTest, ATrainStepReadsTheSameFromItsStoredSummariesAsFromItsRuns) {
  file = training_on_train_and_big();  // two training sequences: each trial has two means
  Pipeline(file, model_setup(), *storage, *executor, log, false).run();
  const auto& step = std::get<studyfile::TrainStep>(file.steps[2]);
  const auto study = storage->find_study(file.name)->id;
  const auto summarized = collect_train(step, *storage, study);
  ASSERT_GE(summarized.trials.size(), 15u);  // a budget of 30 runs, 2 per trial
  // The same step read in parts on several threads (a big step is): the study copied to a file,
  // which each part opens again, and read in parts of 3 trial numbers.
  const auto read_in_parts = [&] {
    slamtune::testing::TempDir dir;
    auto copy = storage::open_storage("sqlite:" + (dir.path() / "copy.db").string());
    storage::copy_studies(*storage, *copy, file.name);
    return collect_train(step, *copy, copy->find_study(file.name)->id, 3);
  };
  const auto expect_same = [](const TrainResult& a, const TrainResult& b) {
    ASSERT_EQ(a.trials.size(), b.trials.size());
    EXPECT_EQ(a.sequence_means, b.sequence_means);
    EXPECT_EQ(a.runs, b.runs);
    EXPECT_EQ(a.run_seconds, b.run_seconds);
    EXPECT_EQ(a.started_at, b.started_at);
    for (std::size_t i = 0; i < a.trials.size(); ++i) {
      EXPECT_EQ(a.trials[i].optimizer_id, b.trials[i].optimizer_id) << i;
      EXPECT_EQ(a.trials[i].config, b.trials[i].config) << i;
      EXPECT_EQ(a.trials[i].objective, b.trials[i].objective) << i;
      EXPECT_EQ(a.trials[i].runs, b.trials[i].runs) << i;
      EXPECT_EQ(a.trials[i].finished_at, b.trials[i].finished_at) << i;
    }
  };
  expect_same(read_in_parts(), summarized);
  // Every told trial carries its runs' summary, and it counts the runs storage holds.
  std::vector<storage::TrialStateChange> strip;
  for (const auto& trial : storage->list_trials(study, std::string("rs"))) {
    ASSERT_TRUE(trial.attributes.contains(kRunsSummaryAttribute)) << trial.key;
    storage::RunFilter filter;
    filter.trial = trial.id;
    EXPECT_EQ(trial.attributes[kRunsSummaryAttribute]["runs"].get<std::size_t>(),
              storage->list_runs(study, filter).size());
    auto attributes = trial.attributes;
    attributes.erase(kRunsSummaryAttribute);
    strip.push_back({trial.id, trial.state, trial.objective, attributes});
  }
  // A study stored before summaries were (or a trial still running) is read from its runs, to
  // the same views.
  storage->set_trial_states(strip);
  const auto from_runs = collect_train(step, *storage, study);
  expect_same(read_in_parts(), from_runs);  // the trials without a summary found across parts
  ASSERT_EQ(from_runs.trials.size(), summarized.trials.size());
  EXPECT_EQ(from_runs.runs, 2 * summarized.trials.size());
  EXPECT_EQ(from_runs.runs, summarized.runs);
  EXPECT_EQ(from_runs.run_seconds, summarized.run_seconds);
  EXPECT_EQ(from_runs.started_at, summarized.started_at);
  EXPECT_GT(summarized.started_at, 0.0);
  for (std::size_t i = 0; i < summarized.trials.size(); ++i) {
    const auto& a = summarized.trials[i];
    const auto& b = from_runs.trials[i];
    EXPECT_EQ(a.optimizer_id, b.optimizer_id);
    EXPECT_EQ(a.config, b.config);
    EXPECT_EQ(a.objective, b.objective);
    EXPECT_EQ(a.runs, b.runs);
    EXPECT_EQ(a.run_seconds, b.run_seconds);
    EXPECT_EQ(a.finished_at, b.finished_at);
    EXPECT_EQ(a.failure, b.failure);
    EXPECT_EQ(summarized.sequence_mean(i, 0), from_runs.sequence_mean(i, 0));
    EXPECT_EQ(summarized.sequence_mean(i, 1), from_runs.sequence_mean(i, 1));
    if (a.objective) {  // a successful trial has a mean on both sequences
      EXPECT_TRUE(summarized.sequence_mean(i, 0).has_value());
      EXPECT_TRUE(summarized.sequence_mean(i, 1).has_value());
    } else {
      EXPECT_FALSE(a.failure.empty());
    }
  }
}

// Trials whose rows are not in the optimiser's order (imported from another study) are read in
// its order, each with its own row of means.
TEST_F(PipelineTest, ATrainStepStoredOutOfTheOptimisersOrderIsReadInItsOrderWithItsMeans) {
  file = training_on_train_and_big();
  Pipeline(file, model_setup(), *storage, *executor, log, false).run();
  const auto& step = std::get<studyfile::TrainStep>(file.steps[2]);
  const auto study = storage->find_study(file.name)->id;
  const auto in_order = collect_train(step, *storage, study);
  const std::size_t n = in_order.trials.size();
  ASSERT_GE(n, 15u);
  // The optimiser's ids reversed: the last trial stored is now the optimiser's first.
  std::vector<storage::TrialStateChange> reverse;
  for (const auto& trial : storage->list_trials(study, std::string("rs"))) {
    auto attributes = trial.attributes;
    attributes["optimizer_id"] = 1000 - attributes["optimizer_id"].get<std::int64_t>();
    reverse.push_back({trial.id, trial.state, trial.objective, attributes});
  }
  storage->set_trial_states(reverse);
  const auto reversed = collect_train(step, *storage, study);
  ASSERT_EQ(reversed.trials.size(), n);
  ASSERT_EQ(reversed.sequence_means.size(), 2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& was = in_order.trials[n - 1 - i];
    EXPECT_EQ(reversed.trials[i].optimizer_id, 1000 - was.optimizer_id);
    EXPECT_EQ(reversed.trials[i].config, was.config);
    EXPECT_EQ(reversed.trials[i].objective, was.objective);
    EXPECT_EQ(reversed.sequence_mean(i, 0), in_order.sequence_mean(n - 1 - i, 0));
    EXPECT_EQ(reversed.sequence_mean(i, 1), in_order.sequence_mean(n - 1 - i, 1));
  }
}

// Training compares configs on common seeds (run k of every config shares seed k), and a
// config asked again - the GA re-running its parents - gets fresh seeds, not a copy of its run.
TEST_F(PipelineTest, ReRunConfigsInTrainingGetFreshSeedsAndConfigsShareTheirFirstSeed) {
  file = with_training("optimizer: {kind: ga, population: 8, generations: 4}, budget: {runs: 32}");
  Pipeline pipeline(file, model_setup(), *storage, *executor, log, false);
  pipeline.run();
  std::map<storage::TrialId, std::string> config_of_trial;
  for (const auto& trial : storage->list_trials(1, "rs")) {
    config_of_trial[trial.id] = config_key(trial.config);
  }
  storage::RunFilter filter;
  filter.step = "rs";
  std::map<std::string, std::vector<std::uint64_t>> seeds_of_config;
  for (const auto& run : storage->list_runs(1, filter)) {
    seeds_of_config[config_of_trial.at(run.trial)].push_back(run.spec.seed);
  }
  ASSERT_GT(seeds_of_config.size(), 1u);
  std::size_t re_run = 0;
  std::set<std::uint64_t> first_seeds;
  for (const auto& [config, seeds] : seeds_of_config) {
    first_seeds.insert(seeds.front());
    const std::set<std::uint64_t> distinct(seeds.begin(), seeds.end());
    EXPECT_EQ(distinct.size(), seeds.size()) << config << " ran twice on one seed";
    if (seeds.size() > 1) ++re_run;
  }
  EXPECT_GT(re_run, 0u);              // the GA did re-run parents
  EXPECT_EQ(first_seeds.size(), 1u);  // every config's first run used the same seed
}

// With confirm_runs, a config that beats the incumbent on its first run is raced on fresh seeds
// before it takes over; the stored incumbent history ends at a config with that many runs, its
// mean the mean of those runs, and a resumed study rebuilds the same history without a run.
TEST_F(PipelineTest, ConfirmingReRunsDecideTheIncumbentAndItsHistorySurvivesAResume) {
  file = with_training("optimizer: {kind: random, confirm_runs: 3}, budget: {runs: 30}");
  {
    Pipeline pipeline(file, model_setup(), *storage, *executor, log, false);
    pipeline.run();
  }
  const auto results = collect_results(file, *storage);
  const auto& train = results.trains[0];
  std::map<std::string, std::vector<double>> values;  // per config: each run's ATE
  std::set<std::string> seen;
  std::size_t confirming = 0;
  for (const auto& trial : train.trials) {
    const std::string key = config_key(trial.config);
    if (trial.confirms) {
      ++confirming;
      EXPECT_TRUE(seen.contains(key)) << "a confirming trial re-runs an earlier config";
      // Doubling stages: never more new runs than it had, never beyond 3 in all.
      EXPECT_LE(static_cast<std::size_t>(trial.repeats), values[key].size());
      EXPECT_LE(static_cast<std::size_t>(trial.repeats) + values[key].size(), 3u);
    }
    seen.insert(key);
    for (std::int64_t r = 0; r < trial.repeats; ++r) values[key].push_back(*trial.objective);
  }
  EXPECT_GT(confirming, 0u);
  ASSERT_FALSE(train.incumbents.empty());
  for (std::size_t i = 1; i < train.incumbents.size(); ++i) {
    EXPECT_GE(train.incumbents[i].runs, train.incumbents[i - 1].runs);
  }
  const auto& last = train.incumbents.back();
  EXPECT_EQ(last.config_runs, 3);
  const auto& runs = values.at(config_key(last.config));
  EXPECT_NEAR(last.mean, mean(runs), 1e-12);
  // No config with 3 runs has a lower mean.
  for (const auto& [key, v] : values) {
    if (v.size() >= 3) {
      EXPECT_GE(mean(v), last.mean - 1e-12) << key;
    }
  }

  const std::size_t executed = executor->executed;
  for (const auto* step : {"baseline", "sensitivity", "rs", "select", "test", "full"}) {
    storage->set_study_value(1, std::string("done:") + step, nullptr);
  }
  Pipeline again(file, model_setup(), *storage, *executor, log, true);
  again.run();
  EXPECT_EQ(executor->executed, executed);
  const auto resumed = collect_results(file, *storage).trains[0].incumbents;
  ASSERT_EQ(resumed.size(), train.incumbents.size());
  for (std::size_t i = 0; i < resumed.size(); ++i) {
    EXPECT_EQ(resumed[i].runs, train.incumbents[i].runs);
    EXPECT_EQ(resumed[i].config, train.incumbents[i].config);
    EXPECT_EQ(resumed[i].mean, train.incumbents[i].mean);
  }
}

TEST_F(PipelineTest, ARaisedBudgetContinuesAFinishedTrainingWithoutRepeatingARun) {
  const auto train_with = [&](const std::string& budget) {
    return with_training("optimizer: {kind: random}, budget: {runs: " + budget + "}");
  };
  file = train_with("30");
  {
    Pipeline pipeline(file, model_setup(), *storage, *executor, log, false);
    for (const auto* step : {"baseline", "sensitivity", "rs"}) pipeline.run(step);
  }
  const auto before = collect_results(file, *storage).trains[0].trials;
  ASSERT_EQ(before.size(), 30u);
  const std::size_t executed = executor->executed;

  file = train_with("40");
  {
    Pipeline pipeline(file, model_setup(), *storage, *executor, log, true);
    pipeline.run("rs");
  }
  EXPECT_NE(log.str().find("[rs] stopped at its budget after 30 runs; the study file allows "
                           "more: continuing"),
            std::string::npos)
      << log.str();
  // The 30 trials replay (same configs, no run), then 10 new trials run once each.
  EXPECT_EQ(executor->executed, executed + 10);
  const auto after = collect_results(file, *storage).trains[0].trials;
  ASSERT_EQ(after.size(), 40u);
  for (std::size_t i = 0; i < before.size(); ++i) {
    EXPECT_EQ(config_key(after[i].config), config_key(before[i].config)) << i;
    EXPECT_EQ(after[i].objective, before[i].objective) << i;
  }
  // Asked again with the same budget, the step is done.
  {
    Pipeline pipeline(file, model_setup(), *storage, *executor, log, true);
    pipeline.run("rs");
  }
  EXPECT_EQ(executor->executed, executed + 10);

  // Once select is stored from the 40-run training, a raised budget would leave it stale.
  {
    Pipeline pipeline(file, model_setup(), *storage, *executor, log, true);
    pipeline.run("select");
  }
  file = train_with("50");
  Pipeline pipeline(file, model_setup(), *storage, *executor, log, true);
  try {
    pipeline.run();
    FAIL() << "a raised budget under a stored select step must be refused";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/tmp/model.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("after 40 runs"), std::string::npos) << what;
    EXPECT_NE(what.find("but select stored results of those 40 runs"), std::string::npos) << what;
  }
  EXPECT_EQ(collect_results(file, *storage).trains[0].trials.size(), 40u);
}

TEST_F(PipelineTest, ATrainingTheOptimiserEndedStaysDoneUnderARaisedBudget) {
  file = with_training("optimizer: {kind: ga, population: 4, generations: 3}, budget: {runs: 100}");
  {
    Pipeline pipeline(file, model_setup(), *storage, *executor, log, false);
    for (const auto* step : {"baseline", "sensitivity", "rs"}) pipeline.run(step);
  }
  const std::size_t executed = executor->executed;
  file = with_training("optimizer: {kind: ga, population: 4, generations: 3}, budget: {runs: 200}");
  Pipeline pipeline(file, model_setup(), *storage, *executor, log, true);
  pipeline.run("rs");
  EXPECT_EQ(executor->executed, executed);
  EXPECT_NE(log.str().find("[rs] done"), std::string::npos) << log.str();
  EXPECT_EQ(log.str().find("continuing"), std::string::npos) << log.str();
}

// A space where every config that runs is worse than the default (a = 1.0 in the model):
// a in [1.3, 2.0], of which a >= 1.9 crashes and the rest have ATE >= 0.172 > 0.118.
exec::StudyInputs hopeless_setup() {
  auto setup = model_setup();
  setup.space = SearchSpace{};
  setup.space.add(Parameter::range("a", ParamType::kFloat, 1.3, 2.0, false, ParamValue{1.6}));
  setup.space.add(Parameter::thesis("b", ParamType::kFloat, ParamValue{1.0}));
  return setup;
}

TEST_F(PipelineTest, WhenNothingPassesEquation41TheTestStepHasNothingToTestAndSaysWhy) {
  Pipeline pipeline(file, hopeless_setup(), *storage, *executor, log, false);
  pipeline.run();
  const auto results = collect_results(file, *storage);
  ASSERT_TRUE(results.selection);
  EXPECT_TRUE(results.selection->empty());
  ASSERT_EQ(results.tests.size(), 2u);
  EXPECT_TRUE(results.tests[0].candidates.empty());
  EXPECT_NE(log.str().find("no trained config passed eq. 4.1"), std::string::npos);
  EXPECT_NE(log.str().find("fallback: best"), std::string::npos);
}

TEST_F(PipelineTest, FallbackBestTestsTheBestTrainedConfigsMarkedAsNotPassed) {
  const std::string text = std::string(kStudy).replace(
      kStudy.find("{top: 3}"), std::string("{top: 3}").size(), "{top: 3, fallback: best}");
  file = studyfile::parse_study_file(text, "/tmp/model.yaml");
  Pipeline pipeline(file, hopeless_setup(), *storage, *executor, log, false);
  pipeline.run();
  const auto results = collect_results(file, *storage);
  ASSERT_TRUE(results.selection);
  ASSERT_EQ(results.selection->size(), 3u);
  const double default_lower = results.baseline->sequences.at("train").summary.interval.lower;
  for (std::size_t i = 0; i < results.selection->size(); ++i) {
    const auto& s = (*results.selection)[i];
    EXPECT_FALSE(s.passed);
    EXPECT_GT(s.objective, default_lower);                               // it really did not pass
    EXPECT_LT(testing::ModelExecutor::number(s.config, "a", 0.0), 1.9);  // a crashing config never
    if (i > 0) {
      EXPECT_LE((*results.selection)[i - 1].objective, s.objective);
    }
  }
  // The test steps ran them: worse than the default everywhere, so no success.
  ASSERT_EQ(results.tests[0].candidates.size(), 3u);
  for (const auto& c : results.tests[0].candidates) {
    EXPECT_DOUBLE_EQ(c.score.rates.success, 0.0);
  }
  EXPECT_NE(log.str().find("did not pass eq. 4.1"), std::string::npos);
}

TEST(StudyFileSelect, AnUnknownFallbackIsAnErrorNamingTheChoices) {
  const std::string text = std::string(kStudy).replace(
      kStudy.find("{top: 3}"), std::string("{top: 3}").size(), "{top: 3, fallback: maybe}");
  try {
    studyfile::parse_study_file(text, "/tmp/model.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("select.fallback: must be one of none, best (got 'maybe')"),
        std::string::npos)
        << e.what();
    EXPECT_EQ(e.line(), 15u);
  }
}

}  // namespace
}  // namespace slamtune::method
