// The validate step and the recommendation: the race's decisions, the study file's held-out
// rules, and whole pipelines on a model target with known noise, where the truth is known: with
// no parameter that matters `recommend` must say "keep the default", and with one that matters it
// must hand out a config that is truly better on the test sequences.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <sstream>

#include "core/input_error.hpp"
#include "core/random.hpp"
#include "method/pipeline.hpp"
#include "method/recommendation.hpp"
#include "method/validation_race.hpp"

namespace slamtune::method {
namespace {

using ::testing::HasSubstr;

// ATE = scale x f(a) x exp(0.3 z_seed + 0.1 z_own): z_seed is shared by every config run with
// that seed on that sequence (the part of the noise common random numbers cancel), z_own is the
// config's own chaos on that seed. f(a) = 1 + effect (a - 0.7)^2; effect 0 is a target whose
// parameters do nothing. "b" is never read.
class NoisyModel : public RunExecutor {
 public:
  NoisyModel(study::Storage& storage, double effect) : storage_(storage), effect_(effect) {}

  bool execute(study::StudyId study, const std::string& step) override {
    const auto worker = storage_.register_worker(study);
    while (const auto run = storage_.claim_run(study, worker.id, step)) {
      const auto trial = storage_.trial(run->trial);
      study::RunResultRecord result;
      result.outcome = target::Outcome::ok;
      result.metrics = {{"ate_rmse", ate(trial.config, run->spec)}};
      storage_.finish_run(run->id, worker.id, result);
    }
    storage_.unregister_worker(worker.id);
    return true;
  }

  double factor(const Config& config) const {
    const auto it = config.find("a");
    const double a = it == config.end() ? 1.0 : to_double(it->second);
    return 1.0 + effect_ * (a - 0.7) * (a - 0.7);
  }

  double ate(const Config& config, const study::RunSpec& spec) const {
    const std::uint64_t where = std::hash<std::string>{}(spec.sequence);
    Rng shared(derive_seed(spec.seed, where));
    Rng own(derive_seed(spec.seed ^ std::hash<std::string>{}(config_key(config)), where));
    std::normal_distribution<double> normal(0.0, 1.0);
    const double scale = spec.sequence.starts_with("val") ? 0.5 : 1.0;
    return scale * factor(config) * std::exp(0.3 * normal(shared) + 0.1 * normal(own));
  }

 private:
  study::Storage& storage_;
  double effect_;
};

std::string study_text(std::uint64_t seed) {
  return "study: race\nseed: " + std::to_string(seed) + R"(
workers: 2
target: {kind: stvo}
sequences:
  train-a: /data/train-a
  train-b: /data/train-b
  val-a: /data/val-a
  val-b: /data/val-b
  test-a: /data/test-a
  test-b: /data/test-b
  test-c: /data/test-c
space:
  a: {type: float, default: 1.0, min: 0.5, max: 2.0}
steps:
  - baseline: {sequences: [train-a, train-b, test-a, test-b, test-c], repeats: 8}
  - train: {name: rs, sequences: [train-a, train-b], optimizer: {kind: random}, budget: {runs: 40},
            parameters: space}
  - select: {top: 3, fallback: best}
  - validate: {sequences: [val-a, val-b], candidates: 3, repeats: {min: 4, max: 12, step: 4},
               require_eq_4_1: false}
  - test: {name: test-full, sequences: [test-a, test-b, test-c], repeats: 8}
)";
}

PipelineSetup setup() {
  PipelineSetup s;
  s.space.add(Parameter::range("a", ParamType::kFloat, 0.5, 2.0));
  for (const auto* name : {"train-a", "train-b", "val-a", "val-b", "test-a", "test-b", "test-c"})
    s.sequences[name] = {name, std::string("/data/") + name, 0, 100, 100};
  return s;
}

struct PipelineAnswer {
  Recommendation recommendation;
  std::optional<double> true_factor;  // f(a) of the recommended config
};

PipelineAnswer run_pipeline(std::uint64_t seed, double effect) {
  const auto file = parse_study_file(study_text(seed), "/tmp/race.yaml");
  auto storage = study::open_storage("sqlite::memory:");
  NoisyModel model(*storage, effect);
  std::ostringstream log;
  Pipeline pipeline(file, setup(), *storage, model, log, false);
  pipeline.run();
  PipelineAnswer answer{recommend(file, collect_results(file, *storage)), std::nullopt};
  if (answer.recommendation.use_config)
    answer.true_factor = model.factor(answer.recommendation.candidate->config);
  return answer;
}

// 100 whole pipelines whose target ignores its parameters: every "gain" is luck. The race's
// family-wise error is <= alpha = 0.05, so >= 95 of them must keep the default. Deterministic
// (fixed seeds), and it cannot pass by always saying "default": the next test needs the opposite.
TEST(Recommendation, KeepsTheDefaultWhenNoParameterMatters) {
  std::size_t kept = 0;
  constexpr std::uint64_t kPipelines = 100;
  for (std::uint64_t seed = 1; seed <= kPipelines; ++seed) {
    const auto answer = run_pipeline(seed, 0.0);
    if (!answer.recommendation.use_config) {
      ++kept;
      EXPECT_THAT(answer.recommendation.reason, HasSubstr("keep the default"));
    }
  }
  std::cout << "[ figures  ] kept the default in " << kept << " of " << kPipelines << "\n";
  EXPECT_GE(kept, 95u) << "of " << kPipelines;
}

// With a real effect (the default a = 1.0 is 18 % worse than the optimum a = 0.7), >= 90 % of
// the pipelines recommend a config, and each recommended config is truly better than the default
// (f(a) below f(1.0), known from the model, not judged by the pipeline itself).
TEST(Recommendation, RecommendsAConfigThatIsTrulyBetterWhenOneParameterMatters) {
  constexpr double kEffect = 2.0;
  const double default_factor = 1.0 + kEffect * 0.09;
  std::size_t holds = 0;
  constexpr std::uint64_t kPipelines = 40;
  for (std::uint64_t seed = 1; seed <= kPipelines; ++seed) {
    const auto answer = run_pipeline(seed, kEffect);
    if (answer.true_factor && *answer.true_factor < default_factor) ++holds;
    if (answer.recommendation.use_config) {
      EXPECT_LT(*answer.true_factor, default_factor) << "seed " << seed;
      ASSERT_EQ(answer.recommendation.test.size(), 3u);
      for (const auto& t : answer.recommendation.test) {
        EXPECT_EQ(t.pairs, 8u);
        EXPECT_NE(t.verdict, TestVerdict::worse);
      }
    }
  }
  std::cout << "[ figures  ] a truly better config in " << holds << " of " << kPipelines << "\n";
  EXPECT_GE(holds, 36u) << "of " << kPipelines;  // >= 90 %
}

TEST(Recommendation, JsonHasTheDocumentedShape) {
  const auto answer = run_pipeline(7, 2.0);
  const auto j = recommendation_json(answer.recommendation);
  ASSERT_TRUE(j.contains("recommendation"));
  const std::string kind = j["recommendation"];
  EXPECT_TRUE(kind == "config" || kind == "default");
  EXPECT_TRUE(j["config"].is_object());
  ASSERT_TRUE(j["test"].is_array());
  for (const auto& t : j["test"]) {
    EXPECT_TRUE(t.contains("sequence"));
    EXPECT_TRUE(t["error_reduction_percent"].is_number());
    ASSERT_EQ(t["ci_percent"].size(), 2u);
    EXPECT_LE(t["ci_percent"][0].get<double>(), t["error_reduction_percent"].get<double>());
    EXPECT_GE(t["ci_percent"][1].get<double>(), t["error_reduction_percent"].get<double>());
    EXPECT_TRUE(t["p_value"].is_number());
    const std::string verdict = t["verdict"];
    EXPECT_TRUE(verdict == "better" || verdict == "same" || verdict == "worse");
  }
}

// The ablation step through the pipeline: from the default to {a: 0.7, b: 1.5}, where only a
// matters; the path keeps a first (a real gain) and marks b a passenger, and a resumed study
// replays the same path without a run more.
TEST(AblationStep, FindsTheChangeThatCarriesTheGainAndResumesWithoutRunningAgain) {
  std::string text = study_text(11);
  text.replace(text.find("  a: {type: float"), 0,
               "  b: {type: float, default: 1.0, min: 0.5, max: 2.0}\n");
  text += "  - ablation: {to: {a: 0.7, b: 1.5}, repeats: 6}\n";
  const auto file = parse_study_file(text, "/tmp/race.yaml");
  auto storage = study::open_storage("sqlite::memory:");
  NoisyModel model(*storage, 2.0);
  std::ostringstream log;
  PipelineSetup s = setup();
  s.space.add(Parameter::range("b", ParamType::kFloat, 0.5, 2.0));
  Pipeline(file, s, *storage, model, log, false).run();
  const auto results = collect_results(file, *storage);
  ASSERT_EQ(results.ablations.size(), 1u);
  const auto& path = *results.ablations[0].path;
  ASSERT_TRUE(path.finished);
  ASSERT_EQ(path.stages.size(), 2u);
  EXPECT_EQ(path.stages[0].parameter, "a");
  EXPECT_FALSE(path.stages[0].passenger);
  EXPECT_GT(path.stages[0].gain->reduction_percent, 10.0);  // f(1.0) = 1.18 -> f(0.7) = 1
  EXPECT_EQ(path.stages[1].parameter, "b");
  EXPECT_TRUE(path.stages[1].passenger);
  EXPECT_EQ(config_key(*path.without_passengers), "a=0.7");
  // Stage 1 tries a and b; b is clearly behind a and is raced out before its 6th seed.
  EXPECT_THAT(log.str(), HasSubstr("[ablation] stage 1: a=0.7 (of 2 tried, 1 raced out)"));
  EXPECT_THAT(log.str(), HasSubstr("[ablation] stage 2: b=1.5 (of 1 tried, 0 raced out)"));
  // 2 sequences x 6 seeds for the default, a and {a, b} ({a} is also the config without
  // passengers), and fewer for b: less than the 4 x 12 runs without racing.
  study::RunFilter filter;
  filter.step = "ablation";
  const auto runs = storage->list_runs(storage->find_study("race")->id, filter);
  EXPECT_LT(runs.size(), 4u * 12u);
  EXPECT_GT(runs.size(), 3u * 12u);
  std::ostringstream again;
  Pipeline(file, s, *storage, model, again, true).run();
  EXPECT_EQ(storage->list_runs(storage->find_study("race")->id, filter).size(), runs.size());
  EXPECT_THAT(again.str(), HasSubstr("[ablation] done"));
}

// --- the race on hand-made runs

ValidateStep race_step(std::size_t min, std::size_t max, std::size_t step) {
  ValidateStep s;
  s.sequences = {"v1", "v2"};
  s.candidates = 3;
  s.min_repeats = min;
  s.max_repeats = max;
  s.repeats_step = step;
  return s;
}

RaceRuns runs(std::size_t repeats, const std::function<std::optional<double>(int, int)>& ate) {
  RaceRuns out;
  for (int s = 0; s < 2; ++s)
    for (int r = 0; r < static_cast<int>(repeats); ++r) out[{s == 0 ? "v1" : "v2", r}] = ate(s, r);
  return out;
}

TEST(ValidationRace, DecidesEachCandidateAndStopsWhenNoneIsUndecided) {
  const auto step = race_step(4, 12, 4);
  EXPECT_EQ(step.looks(), (std::vector<std::size_t>{4, 8, 12}));
  const auto noise = [](int s, int r) { return 1.0 + 0.05 * std::sin(3.0 * s + 7.0 * r); };
  const RaceRuns def = runs(12, [&](int s, int r) { return noise(s, r); });
  const std::vector<RaceRuns> candidates = {
      runs(12, [&](int s, int r) { return 0.7 * noise(s, r); }),  // clearly better
      runs(12, [&](int s, int r) { return 1.5 * noise(s, r); }),  // clearly worse
      runs(12, [&](int s, int r) -> std::optional<double> {       // crashes on one seed
        if (s == 1 && r == 2) return std::nullopt;
        return 0.6 * noise(s, r);
      })};
  const auto outcome = decide_race(step, def, candidates, {true, true, true});
  EXPECT_TRUE(outcome.finished);
  EXPECT_EQ(outcome.candidates[0].state, RaceState::survived);
  EXPECT_EQ(outcome.candidates[1].state, RaceState::worse_than_default);
  EXPECT_EQ(outcome.candidates[2].state, RaceState::failed);
  EXPECT_EQ(outcome.candidates[1].decided_at_look, 1u);
  EXPECT_EQ(outcome.candidates[2].decided_at_look, 1u);
  // 8 pairs all better: one-sided p 2^-8, Holm x 3 = 0.0117 < 0.05 / 3 looks: survives at once.
  EXPECT_EQ(outcome.candidates[0].decided_at_look, 1u);
  EXPECT_NEAR(outcome.candidates[0].p_holm, 3.0 / 256.0, 1e-12);
  EXPECT_NEAR(outcome.candidates[0].reduction_percent, 30.0, 1e-9);
  EXPECT_EQ(outcome.looks_done, 1u);
  ASSERT_TRUE(outcome.winner);
  EXPECT_EQ(*outcome.winner, 0u);
}

TEST(ValidationRace, AsksForMoreSeedsWhileACandidateIsUndecided) {
  const auto step = race_step(2, 6, 2);
  // Better on 3 of 4 pairs: undecided at the first look, which needs 2 seeds; then the runs of
  // the second look are missing, so the race asks for 4 seeds per sequence.
  const RaceRuns def = runs(2, [](int, int) { return 1.0; });
  const std::vector<RaceRuns> candidates = {
      runs(2, [](int s, int r) { return s == 0 && r == 0 ? 1.1 : 0.9; })};
  const auto outcome = decide_race(step, def, candidates, {true});
  EXPECT_FALSE(outcome.finished);
  EXPECT_EQ(outcome.looks_done, 1u);
  EXPECT_EQ(outcome.next_repeats, 4u);
  EXPECT_EQ(outcome.candidates[0].state, RaceState::undecided);
  EXPECT_EQ(outcome.candidates[0].pairs, 4u);
}

TEST(ValidationRace, AWorseCandidateThanTheBestIsEliminatedAndTheIneligibleNeverRace) {
  const auto step = race_step(6, 6, 1);
  const RaceRuns def = runs(6, [](int, int) { return 1.0; });
  const std::vector<RaceRuns> candidates = {
      runs(6, [](int s, int r) { return 0.50 + 0.001 * (s + r); }),
      runs(6, [](int s, int r) { return 0.90 + 0.001 * (s + r); }),
      runs(6, [](int, int) { return 0.1; })};
  const auto outcome = decide_race(step, def, candidates, {true, true, false});
  EXPECT_EQ(outcome.candidates[0].state, RaceState::survived);
  EXPECT_EQ(outcome.candidates[1].state, RaceState::worse_than_best);
  EXPECT_EQ(outcome.candidates[2].state, RaceState::not_eligible);
  EXPECT_EQ(*outcome.winner, 0u);
}

// --- the study file's rules

std::string with_steps(const std::string& steps) {
  return R"(study: s
target: {kind: stvo}
sequences:
  train: /data/train
  train-late: {path: /data/train, frames: "50:"}
  train-early: {path: /data/train, frames: "0:40"}
  val: /data/val
  test: /data/test
space:
  a: {type: float, default: 1.0, min: 0.5, max: 2.0}
steps:
  - baseline: {sequences: [train-early, test, train], repeats: 5}
  - train: {sequences: [train-early], optimizer: {kind: random}, budget: {runs: 10}}
  - select: {top: 2}
)" + steps;
}

std::string file_error(const std::string& text) {
  try {
    parse_study_file(text, "/tmp/s.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StudyFileValidate, HeldOutSequencesMustBeUnseen) {
  EXPECT_EQ(file_error(with_steps("  - validate: {sequences: [val, train-late], repeats: 8}\n")),
            "");
  EXPECT_THAT(file_error(with_steps("  - validate: {sequences: [val, train-early], repeats: 8}\n")),
              HasSubstr("/tmp/s.yaml:15: validation sequence 'train-early' is 'train-early'"));
  // Another name for frames the training used is caught too.
  EXPECT_THAT(file_error(with_steps("  - validate: {sequences: [train], repeats: 8}\n")),
              HasSubstr("validation sequence 'train' covers the frames of 'train-early'"));
  EXPECT_THAT(file_error(with_steps("  - validate: {sequences: [val], repeats: 8}\n"
                                    "  - test: {sequences: [val]}\n")),
              HasSubstr("test sequence 'val' is 'val', which validates the candidates"));
}

TEST(StudyFileValidate, ARaceMustBeAbleToReachSignificance) {
  EXPECT_THAT(file_error(with_steps("  - validate: {sequences: [val], repeats: 1}\n")),
              HasSubstr("a race needs at least 2 sequences x seeds"));
  EXPECT_THAT(file_error(with_steps("  - validate: {sequences: [val], repeats: 4}\n")),
              HasSubstr("with 1 sequences x 4 seeds = 4 pairs the smallest possible p-value is "
                        "0.0625"));
  EXPECT_THAT(
      file_error(with_steps("  - validate: {sequences: [val], repeats: {min: 9, max: 3}}\n")),
      HasSubstr("repeats: min 9 is above max 3"));
  EXPECT_THAT(file_error(with_steps(
                  "  - validate: {sequences: [val], repeats: 12, require_eq_4_1: maybe}\n")),
              HasSubstr("/tmp/s.yaml:15: 'require_eq_4_1': true or false"));
}

TEST(StudyFileValidate, RecommendBeforeTheRaceSaysWhatToRun) {
  const auto file = parse_study_file(with_steps("  - validate: {sequences: [val], repeats: 12}\n"),
                                     "/tmp/s.yaml");
  auto storage = study::open_storage("sqlite::memory:");
  storage->open_study("s");
  try {
    recommend(file, collect_results(file, *storage));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the validate step 'validate' has not run"));
    EXPECT_THAT(e.what(), HasSubstr("slamtune study run /tmp/s.yaml --resume"));
  }
  const auto no_race = parse_study_file(with_steps(""), "/tmp/s.yaml");
  try {
    recommend(no_race, collect_results(no_race, *storage));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the study has no validate step"));
  }
}

}  // namespace
}  // namespace slamtune::method
