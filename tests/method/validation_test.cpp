// The validate step and the recommendation: the race's decisions, the study file's held-out
// rules, and whole pipelines on a model target with known noise, where the truth is known: with
// no parameter that matters `recommend` must say "keep the default", and with one that matters it
// must hand out a config that is truly better on the test sequences.
#include <fmt/format.h>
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

// ATE = scale x f(a) x exp(interaction z_config,sequence) x exp(shared z_seed + own z_own):
// z_seed is shared by every config run with that seed on that sequence (the part of the noise
// common random numbers cancel), z_own is the config's own chaos on that seed, and
// z_config,sequence is how this config suits this sequence: an effect that helps on one street and
// hurts on another, zero on average over sequences. f(a) = 1 + effect (a - 0.7)^2; effect 0 is a
// target whose parameters do nothing on average. A deterministic model has no seed noise at all:
// every repeat is a copy, and its trajectory digest says so. "b" is never read.
struct ModelShape {
  double effect = 0.0;       // f(a)'s curvature: the real effect, the same on every sequence
  double interaction = 0.0;  // sd of the config x sequence effect on the log scale
  double shared = 0.3;       // sd of the seed's noise shared by the configs (log scale)
  double own = 0.1;          // sd of each config's own noise per seed (log scale)
  bool deterministic = false;
  // Which world the sequences are drawn from: how each config suits each sequence is drawn anew
  // in each world, so that the default's own quirks are not the same in every pipeline.
  std::uint64_t world = 0;
};

class NoisyModel : public exec::RunExecutor {
 public:
  NoisyModel(storage::Storage& storage, ModelShape shape) : storage_(storage), shape_(shape) {}
  NoisyModel(storage::Storage& storage, double effect) : NoisyModel(storage, ModelShape{effect}) {}

  bool execute(storage::StudyId study, const std::string& step) override {
    const auto worker = storage_.register_worker(study);
    while (const auto run = storage_.claim_run(study, worker.id, step)) {
      const auto trial = storage_.trial(run->trial);
      storage::RunResultRecord result;
      result.outcome = target::Outcome::ok;
      result.metrics = {{"ate_rmse", ate(trial.config, run->spec)},
                        {kTrajectoryDigestMetric, digest(trial.config, run->spec)}};
      storage_.finish_run(run->id, worker.id, result);
    }
    storage_.unregister_worker(worker.id);
    return true;
  }

  double factor(const Config& config) const {
    const auto it = config.find("a");
    const double a = it == config.end() ? 1.0 : to_double(it->second);
    return 1.0 + shape_.effect * (a - 0.7) * (a - 0.7);
  }

  // What the config's error on the sequence is without seed noise: the truth a deterministic
  // target's runs give exactly.
  double noiseless_ate(const Config& config, const std::string& sequence) const {
    const double scale = sequence.starts_with("val") ? 0.5 : 1.0;
    Rng suits(derive_seed(std::hash<std::string>{}(config_key(config)) ^ shape_.world,
                          std::hash<std::string>{}(sequence)));
    std::normal_distribution<double> normal(0.0, 1.0);
    return scale * factor(config) * std::exp(shape_.interaction * normal(suits));
  }

  double ate(const Config& config, const storage::RunSpec& spec) const {
    if (shape_.deterministic) return noiseless_ate(config, spec.sequence);
    const std::uint64_t where = std::hash<std::string>{}(spec.sequence);
    Rng shared(derive_seed(spec.seed, where));
    Rng own(derive_seed(spec.seed ^ std::hash<std::string>{}(config_key(config)), where));
    std::normal_distribution<double> normal(0.0, 1.0);
    return noiseless_ate(config, spec.sequence) *
           std::exp(shape_.shared * normal(shared) + shape_.own * normal(own));
  }

  // A stand-in for the trajectory's digest: the same for copies, different when the seed
  // changes anything.
  std::string digest(const Config& config, const storage::RunSpec& spec) const {
    std::string what = config_key(config) + "@" + spec.sequence;
    if (!shape_.deterministic) what += "#" + std::to_string(spec.seed);
    return std::to_string(std::hash<std::string>{}(what));
  }

 private:
  storage::Storage& storage_;
  ModelShape shape_;
};

// Eight validation sequences: the race's unit is the sequence, and 3 candidates over 3 looks
// need 3 x 2^-m < 0.05 / 3, m >= 8.
const std::vector<std::string> kValidation = {"val-a", "val-b", "val-c", "val-d",
                                              "val-e", "val-f", "val-g", "val-h"};

std::string study_text(std::uint64_t seed) {
  std::string sequences;
  for (const auto& v : kValidation) sequences += "  " + v + ": /data/" + v + "\n";
  return "study: race\nseed: " + std::to_string(seed) + R"(
workers: 2
target: {kind: stvo}
sequences:
  train-a: /data/train-a
  train-b: /data/train-b
)" + sequences +
         R"(  test-a: /data/test-a
  test-b: /data/test-b
  test-c: /data/test-c
space:
  a: {type: float, default: 1.0, min: 0.5, max: 2.0}
steps:
  - baseline: {sequences: [train-a, train-b, test-a, test-b, test-c], repeats: 8}
  - train: {name: rs, sequences: [train-a, train-b], optimizer: {kind: random}, budget: {runs: 40},
            parameters: space}
  - select: {top: 3, fallback: best}
  - validate: {sequences: [val-a, val-b, val-c, val-d, val-e, val-f, val-g, val-h], candidates: 3,
               repeats: {min: 4, max: 12, step: 4}, require_eq_4_1: false}
  - test: {name: test-full, sequences: [test-a, test-b, test-c], repeats: 8}
)";
}

exec::StudyInputs setup() {
  exec::StudyInputs s;
  s.space.add(Parameter::range("a", ParamType::kFloat, 0.5, 2.0));
  std::vector<std::string> names = {"train-a", "train-b", "test-a", "test-b", "test-c"};
  names.insert(names.end(), kValidation.begin(), kValidation.end());
  for (const auto& name : names) s.sequences[name] = {name, "/data/" + name, 0, 100, 100};
  return s;
}

struct PipelineAnswer {
  Recommendation recommendation;
  std::optional<double> true_factor;  // f(a) of the recommended config
  bool race_survivor = false;         // the race let a candidate through
  // What the rule slamtune once used would have said on the same runs: every (sequence, seed)
  // pair pooled into one signed-rank test per candidate, Holm, the same threshold.
  bool pooled_survivor = false;
  std::size_t validation_runs = 0;
  std::string log;
};

PipelineAnswer run_pipeline(std::uint64_t seed, ModelShape shape) {
  shape.world = derive_seed(seed, 0x5eed);
  const auto file = studyfile::parse_study_file(study_text(seed), "/tmp/race.yaml");
  auto storage = storage::open_storage("sqlite::memory:");
  NoisyModel model(*storage, shape);
  std::ostringstream log;
  Pipeline pipeline(file, setup(), *storage, model, log, false);
  pipeline.run();
  const auto results = collect_results(file, *storage);
  PipelineAnswer answer;
  answer.recommendation = recommend(file, results);
  if (answer.recommendation.use_config)
    answer.true_factor = model.factor(answer.recommendation.candidate->config);
  const auto& validation = results.validations.at(0);
  answer.race_survivor = validation.race.winner.has_value();
  std::map<storage::TrialId, std::map<std::pair<std::string, std::int64_t>, std::optional<double>>>
      by_trial;
  storage::RunFilter filter;
  filter.step = "validate";
  for (const auto& run : storage->list_runs(storage->find_study("race")->id, filter))
    by_trial[run.trial][{run.spec.sequence, run.spec.repeat}] = run.result->ate_rmse();
  std::vector<double> pooled_p;
  for (const auto& c : validation.candidates) {
    std::vector<std::optional<double>> def, cand;
    for (const auto& [key, ate] : by_trial[c.trial]) {
      const auto d = by_trial[*validation.default_trial].find(key);
      if (d == by_trial[*validation.default_trial].end()) continue;
      def.push_back(d->second);
      cand.push_back(ate);
    }
    pooled_p.push_back(wilcoxon_signed_rank(paired_log_ratios(def, cand)).p_greater);
  }
  for (const double p : holm_adjust(pooled_p))
    answer.pooled_survivor = answer.pooled_survivor || p < validation.race.threshold;
  answer.validation_runs = results.validations.at(0).runs;
  answer.log = log.str();
  return answer;
}

PipelineAnswer run_pipeline(std::uint64_t seed, double effect) {
  return run_pipeline(seed, ModelShape{effect});
}

// Whole pipelines of a model whose configs are no better than the default on average over
// sequences: every "gain" is luck or a sequence's quirk. Counts how often the race let a
// candidate through and how often `recommend` kept the default.
struct NullCounts {
  std::size_t survived = 0;
  std::size_t pooled_survived = 0;
  std::size_t kept = 0;
};
NullCounts null_pipelines(const ModelShape& shape, std::uint64_t pipelines) {
  NullCounts counts;
  for (std::uint64_t seed = 1; seed <= pipelines; ++seed) {
    const auto answer = run_pipeline(seed, shape);
    counts.survived += answer.race_survivor;
    counts.pooled_survived += answer.pooled_survivor;
    if (!answer.recommendation.use_config) {
      ++counts.kept;
      EXPECT_THAT(answer.recommendation.reason, HasSubstr("keep the default"));
    }
  }
  return counts;
}

// 100 whole pipelines whose target ignores its parameters: every "gain" is luck. The race's
// family-wise error is <= alpha = 0.05, so >= 95 of them must keep the default. Deterministic
// (fixed seeds), and it cannot pass by always saying "default": the next test needs the opposite.
TEST(Recommendation, KeepsTheDefaultWhenNoParameterMatters) {
  constexpr std::uint64_t kPipelines = 100;
  const auto counts = null_pipelines(ModelShape{}, kPipelines);
  std::cout << "[ figures  ] no parameter matters: the race let a candidate through in "
            << counts.survived << " of " << kPipelines << ", recommend kept the default in "
            << counts.kept << "\n";
  EXPECT_LE(counts.survived, 5u) << "of " << kPipelines;
  EXPECT_GE(counts.kept, 95u) << "of " << kPipelines;
}

// With a real effect (the default a = 1.0 is 18 % worse than the optimum a = 0.7), >= 90 % of
// the pipelines recommend a config, and each recommended config is truly better than the default
// (f(a) below f(1.0), known from the model, not judged by the pipeline itself).
TEST(Recommendation, RecommendsAConfigThatIsTrulyBetterWhenOneParameterMatters) {
  constexpr double kEffect = 2.0;
  const double default_factor = 1.0 + kEffect * 0.09;
  std::size_t holds = 0;
  constexpr std::uint64_t kPipelines = 100;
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
  EXPECT_GE(holds, 90u) << "of " << kPipelines;
}

// (b) An effect that changes from sequence to sequence, zero on average, with small seed noise:
// many seeds on each sequence measure each sequence's quirk precisely, and pooling them made
// "better on these 6 sequences" look like "better anywhere" (a survivor in 19 % of pipelines).
// With the sequence as the unit, the race's family-wise error is <= alpha.
TEST(Recommendation, KeepsTheDefaultWhenTheEffectOnlyChangesFromSequenceToSequence) {
  ModelShape shape;
  shape.interaction = 0.15;
  shape.shared = 0.05;
  shape.own = 0.03;
  constexpr std::uint64_t kPipelines = 100;
  const auto counts = null_pipelines(shape, kPipelines);
  std::cout << "[ figures  ] interaction only: the race let a candidate through in "
            << counts.survived << " of " << kPipelines << " (pooling sequences x seeds would "
            << "have in " << counts.pooled_survived << "), recommend kept the default in "
            << counts.kept << "\n";
  EXPECT_LE(counts.survived, 5u) << "of " << kPipelines;
  // The model is the trap it is meant to be: the pooled rule fails it.
  EXPECT_GT(counts.pooled_survived, 10u) << "of " << kPipelines;
  EXPECT_GE(counts.kept, 95u) << "of " << kPipelines;
}

// (a) A deterministic target (every repeat a copy) whose configs differ only by how they suit
// each sequence: 12 seeds on a sequence are one observation. Its repeats beyond the first two are
// never run, and the looks that would only add seeds are dropped.
TEST(Recommendation, KeepsTheDefaultOnADeterministicTargetAndRunsNoCopies) {
  ModelShape shape;
  shape.interaction = 0.15;
  shape.deterministic = true;
  constexpr std::uint64_t kPipelines = 100;
  std::size_t survived = 0, kept = 0;
  for (std::uint64_t seed = 1; seed <= kPipelines; ++seed) {
    const auto answer = run_pipeline(seed, shape);
    survived += answer.race_survivor;
    kept += !answer.recommendation.use_config;
    // The default and at most 3 candidates, 2 repeats on each of the 8 validation sequences.
    EXPECT_LE(answer.validation_runs, 4u * 8u * 2u) << "seed " << seed;
    EXPECT_TRUE(answer.recommendation.deterministic) << "seed " << seed;
    if (seed == 1) {
      EXPECT_THAT(answer.log, HasSubstr("[validate] the target is deterministic"));
      EXPECT_THAT(answer.log, HasSubstr("[baseline] 5 of 5 (config, sequence) pairs gave "
                                        "bit-identical trajectories"));
    }
  }
  std::cout << "[ figures  ] deterministic, interaction only: the race let a candidate through in "
            << survived << " of " << kPipelines << ", recommend kept the default in " << kept
            << "\n";
  EXPECT_LE(survived, 5u) << "of " << kPipelines;
  EXPECT_GE(kept, 95u) << "of " << kPipelines;
}

// A deterministic target with a real effect that holds on every sequence (beside a small
// sequence quirk): the recommended config is truly better, and each test sequence's error
// reduction is the exact one, with no p-value or interval where there is no noise to test.
TEST(Recommendation, OnADeterministicTargetTheErrorReductionIsExactAndTheVerdictItsSign) {
  ModelShape shape;
  shape.effect = 2.0;
  shape.interaction = 0.03;
  shape.deterministic = true;
  const double default_factor = 1.0 + shape.effect * 0.09;
  constexpr std::uint64_t kPipelines = 100;
  std::size_t holds = 0;
  for (std::uint64_t seed = 1; seed <= kPipelines; ++seed) {
    const auto file = studyfile::parse_study_file(study_text(seed), "/tmp/race.yaml");
    auto storage = storage::open_storage("sqlite::memory:");
    shape.world = derive_seed(seed, 0x5eed);
    NoisyModel model(*storage, shape);
    std::ostringstream log;
    Pipeline(file, setup(), *storage, model, log, false).run();
    const auto rec = recommend(file, collect_results(file, *storage));
    if (!rec.use_config) continue;
    const auto& config = rec.candidate->config;
    if (model.factor(config) < default_factor) ++holds;
    ASSERT_EQ(rec.test.size(), 3u);
    for (const auto& t : rec.test) {
      EXPECT_TRUE(t.deterministic);
      EXPECT_FALSE(t.reduction);  // no interval, no p-value
      ASSERT_TRUE(t.exact_reduction_percent);
      const double truth = 100.0 * (1.0 - model.noiseless_ate(config, t.sequence) /
                                              model.noiseless_ate(Config{}, t.sequence));
      EXPECT_NEAR(*t.exact_reduction_percent, truth, 1e-9) << t.sequence;
      EXPECT_EQ(t.verdict, truth > 0 ? TestVerdict::better : TestVerdict::worse);
      EXPECT_EQ(t.pairs, 1u);
    }
    const auto j = recommendation_json(rec);
    EXPECT_TRUE(j["deterministic"].get<bool>());
    EXPECT_TRUE(j["test"][0]["deterministic"].get<bool>());
    EXPECT_TRUE(j["test"][0]["p_value"].is_null());
    EXPECT_TRUE(j["test"][0]["ci_percent"].is_null());
    EXPECT_TRUE(j["test"][0]["error_reduction_percent"].is_number());
  }
  std::cout << "[ figures  ] deterministic, real effect: a truly better config in " << holds
            << " of " << kPipelines << "\n";
  EXPECT_GE(holds, 90u) << "of " << kPipelines;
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
  text += "  - ablation: {to: {a: 0.7, b: 1.5}, sequences: [val-a, val-b], repeats: 6}\n";
  const auto file = studyfile::parse_study_file(text, "/tmp/race.yaml");
  auto storage = storage::open_storage("sqlite::memory:");
  NoisyModel model(*storage, 2.0);
  std::ostringstream log;
  exec::StudyInputs s = setup();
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
  storage::RunFilter filter;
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

studyfile::ValidateStep race_step(std::size_t sequences, std::size_t min, std::size_t max,
                                  std::size_t step) {
  studyfile::ValidateStep s;
  for (std::size_t i = 0; i < sequences; ++i) s.sequences.push_back(fmt::format("v{}", i));
  s.candidates = 3;
  s.min_repeats = min;
  s.max_repeats = max;
  s.repeats_step = step;
  return s;
}

// Runs of `repeats` seeds on `sequences` sequences; a run's digest is its ATE's bits, so runs
// with equal ATEs are copies (a deterministic config) and others are not.
FinishedRuns runs(std::size_t sequences, std::size_t repeats,
                  const std::function<std::optional<double>(int, int)>& ate) {
  FinishedRuns out;
  for (int s = 0; s < static_cast<int>(sequences); ++s) {
    for (int r = 0; r < static_cast<int>(repeats); ++r) {
      const auto value = ate(s, r);
      out[{fmt::format("v{}", s), r}] = {value, value ? fmt::format("{:a}", *value) : ""};
    }
  }
  return out;
}

TEST(ValidationRace, DecidesEachCandidateAndStopsWhenNoneIsUndecided) {
  const auto step = race_step(8, 4, 12, 4);
  EXPECT_EQ(step.looks(), (std::vector<std::size_t>{4, 8, 12}));
  const auto noise = [](int s, int r) { return 1.0 + 0.05 * std::sin(3.0 * s + 7.0 * r); };
  const auto def = runs(8, 12, [&](int s, int r) { return noise(s, r); });
  const std::vector<FinishedRuns> candidates = {
      runs(8, 12, [&](int s, int r) { return 0.7 * noise(s, r); }),  // clearly better
      runs(8, 12, [&](int s, int r) { return 1.5 * noise(s, r); }),  // clearly worse
      runs(8, 12, [&](int s, int r) -> std::optional<double> {       // crashes on one seed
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
  // 8 sequences all better: one-sided p 2^-8, Holm x 3 = 0.0117 < 0.05 / 3 looks: survives at
  // once. 32 runs, 4 seeds on each sequence, but 8 observations.
  EXPECT_EQ(outcome.candidates[0].decided_at_look, 1u);
  EXPECT_EQ(outcome.candidates[0].test.n, 8u);
  EXPECT_EQ(outcome.candidates[0].runs, 32u);
  EXPECT_NEAR(outcome.candidates[0].p_holm, 3.0 / 256.0, 1e-12);
  EXPECT_NEAR(outcome.candidates[0].reduction_percent, 30.0, 1e-9);
  ASSERT_EQ(outcome.candidates[0].sequence_log_ratios.size(), 8u);
  for (const double d : outcome.candidates[0].sequence_log_ratios)
    EXPECT_NEAR(d, std::log(1.0 / 0.7), 1e-12);
  EXPECT_EQ(outcome.looks_done, 1u);
  EXPECT_FALSE(outcome.deterministic);
  ASSERT_TRUE(outcome.winner);
  EXPECT_EQ(*outcome.winner, 0u);
}

// Many seeds on few sequences are still few sequences: better by 30 % on both of 2 sequences at
// each of 12 seeds is 2 observations (p 1/4), never a survivor, where pooling the 24 pairs gave
// 2^-24.
TEST(ValidationRace, SeedsNeverAddSequences) {
  auto step = race_step(2, 12, 12, 1);
  step.candidates = 1;
  const auto noise = [](int s, int r) { return 1.0 + 0.05 * std::sin(3.0 * s + 7.0 * r); };
  const auto def = runs(2, 12, [&](int s, int r) { return noise(s, r); });
  const auto outcome = decide_race(
      step, def, {runs(2, 12, [&](int s, int r) { return 0.7 * noise(s, r); })}, {true});
  EXPECT_TRUE(outcome.finished);
  EXPECT_EQ(outcome.candidates[0].state, RaceState::undecided);
  EXPECT_EQ(outcome.candidates[0].test.n, 2u);
  EXPECT_DOUBLE_EQ(outcome.candidates[0].test.p_greater, 0.25);
  EXPECT_EQ(outcome.candidates[0].runs, 24u);
  EXPECT_FALSE(outcome.winner);
}

// Better on half the sequences, worse on the other half, by the same amounts: a sequence quirk,
// not a gain, however precisely the seeds measure it.
TEST(ValidationRace, AnEffectThatChangesSignFromSequenceToSequenceIsNoGain) {
  const auto step = race_step(8, 12, 12, 1);
  const auto def = runs(8, 12, [](int, int r) { return 1.0 + 0.001 * r; });
  const auto quirky = runs(8, 12, [](int s, int r) {
    return (s % 2 == 0 ? 0.8 : 1.25) * (1.0 + 0.001 * r) * (1.0 + 0.01 * s);
  });
  const auto outcome = decide_race(step, def, {quirky}, {true});
  EXPECT_EQ(outcome.candidates[0].state, RaceState::undecided);
  EXPECT_GT(outcome.candidates[0].test.p_greater, 0.2);
  EXPECT_FALSE(outcome.winner);
}

// A look first asks for 2 seeds per sequence; only where those were not copies does it ask for
// the look's full count.
TEST(ValidationRace, AsksForTwoSeedsFirstAndMoreOnlyWhereTheyWereNotCopies) {
  const auto step = race_step(8, 4, 12, 4);
  const auto empty = decide_race(step, {}, {FinishedRuns{}}, {true});
  EXPECT_FALSE(empty.finished);
  EXPECT_EQ(empty.next_repeats, 4u);
  ASSERT_EQ(empty.repeats_needed.size(), 2u);
  EXPECT_EQ(empty.repeats_needed[0], std::vector<std::size_t>(8, 2));
  EXPECT_EQ(empty.repeats_needed[1], std::vector<std::size_t>(8, 2));
  // The default gives copies on every sequence, the candidate on sequences 0-3 only.
  const auto def = runs(8, 2, [](int s, int) { return 1.0 + 0.1 * s; });
  const auto cand = runs(8, 2, [](int s, int r) { return s < 4 ? 0.9 : 0.9 + 0.01 * r; });
  const auto second = decide_race(step, def, {cand}, {true});
  EXPECT_FALSE(second.finished);
  EXPECT_EQ(second.repeats_needed[0], std::vector<std::size_t>(8, 2));
  EXPECT_EQ(second.repeats_needed[1], (std::vector<std::size_t>{2, 2, 2, 2, 4, 4, 4, 4}));
}

// A deterministic target: every repeat is a copy. The race decides on the first two repeats of
// each sequence and drops the looks that would only add seeds.
TEST(ValidationRace, ADeterministicTargetIsDecidedOnTwoRepeatsAndItsLaterLooksAreDropped) {
  const auto step = race_step(8, 4, 12, 4);
  // Better on 5 of 8 sequences: W+ = 30 of 36, p = 13/256, undecided.
  const auto def = runs(8, 2, [](int s, int) { return 1.0 + 0.1 * s; });
  const auto cand = runs(8, 2, [](int s, int) { return (s < 5 ? 0.8 : 1.1) * (1.0 + 0.1 * s); });
  const auto outcome = decide_race(step, def, {cand}, {true});
  EXPECT_TRUE(outcome.finished);
  EXPECT_TRUE(outcome.deterministic);
  EXPECT_EQ(outcome.looks_done, 1u);
  EXPECT_EQ(outcome.looks_dropped, 2u);
  EXPECT_EQ(outcome.default_deterministic_sequences, 8u);
  EXPECT_EQ(outcome.candidates[0].deterministic_sequences, 8u);
  EXPECT_EQ(outcome.candidates[0].runs, 8u);  // one observation per sequence
  EXPECT_EQ(outcome.candidates[0].state, RaceState::undecided);
  EXPECT_EQ(outcome.candidates[0].test.n, 8u);
  EXPECT_NEAR(outcome.candidates[0].test.p_greater, 13.0 / 256.0, 1e-12);
  EXPECT_NEAR(outcome.candidates[0].reduction_percent,
              100.0 * (1.0 - std::exp(-(5.0 * std::log(1.25) + 3.0 * std::log(1.0 / 1.1)) / 8.0)),
              1e-9);
}

TEST(ValidationRace, AWorseCandidateThanTheBestIsEliminatedAndTheIneligibleNeverRace) {
  const auto step = race_step(8, 6, 6, 1);
  const auto def = runs(8, 6, [](int, int r) { return 1.0 + 0.001 * r; });
  const std::vector<FinishedRuns> candidates = {
      runs(8, 6, [](int s, int r) { return 0.50 + 0.001 * (s + r); }),
      runs(8, 6, [](int s, int r) { return 0.90 + 0.001 * (s + r); }),
      runs(8, 6, [](int, int r) { return 0.1 + 0.001 * r; })};
  const auto outcome = decide_race(step, def, candidates, {true, true, false});
  EXPECT_EQ(outcome.candidates[0].state, RaceState::survived);
  EXPECT_EQ(outcome.candidates[1].state, RaceState::worse_than_best);
  EXPECT_EQ(outcome.candidates[2].state, RaceState::not_eligible);
  EXPECT_EQ(*outcome.winner, 0u);
}

TEST(ValidationRace, SequencesNeededFollowTheSmallestPossibleP) {
  EXPECT_EQ(studyfile::race_sequences_needed(1, 1, 0.05), 5u);  // 2^-5 = 0.031 < 0.05, 2^-4 is not
  EXPECT_EQ(studyfile::race_sequences_needed(2, 2, 0.05), 7u);  // 2 x 2^-7 = 0.0156 < 0.025
  EXPECT_EQ(studyfile::race_sequences_needed(3, 3, 0.05), 8u);  // 3 x 2^-8 = 0.0117 < 0.0167
  EXPECT_EQ(studyfile::race_sequences_needed(5, 5, 0.05), 9u);  // 5 x 2^-9 = 0.0098 < 0.01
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
  val-b: /data/val-b
  val-c: /data/val-c
  val-d: /data/val-d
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
    studyfile::parse_study_file(text, "/tmp/s.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// One candidate on one look: five sequences reach p 2^-5 < 0.05.
std::string race_of(const std::string& sequences, const std::string& rest = "repeats: 8") {
  return "  - validate: {sequences: [" + sequences + "], candidates: 1, " + rest + "}\n";
}

TEST(StudyFileValidate, HeldOutSequencesMustBeUnseen) {
  EXPECT_EQ(file_error(with_steps(race_of("val, val-b, val-c, val-d, train-late"))), "");
  EXPECT_THAT(file_error(with_steps(race_of("val, val-b, val-c, val-d, train-early"))),
              HasSubstr("/tmp/s.yaml:18: validation sequence 'train-early' is 'train-early'"));
  // Another name for frames the training used is caught too.
  EXPECT_THAT(file_error(with_steps(race_of("val, val-b, val-c, val-d, train"))),
              HasSubstr("validation sequence 'train' covers the frames of 'train-early'"));
  EXPECT_THAT(file_error(with_steps(race_of("val, val-b, val-c, val-d, train-late") +
                                    "  - test: {sequences: [val]}\n")),
              HasSubstr("test sequence 'val' is 'val', which validates the candidates"));
}

TEST(StudyFileValidate, ARaceMustBeAbleToReachSignificance) {
  // Seeds do not make up for sequences: 4 sequences x 100 seeds are 4 observations.
  EXPECT_THAT(file_error(with_steps(race_of("val, val-b, val-c, val-d", "repeats: 100"))),
              HasSubstr("/tmp/s.yaml:18: a race on 4 validation sequences cannot succeed: the "
                        "sequence is the unit of evidence (seeds only reduce each sequence's "
                        "noise), and 4 sequences give a smallest possible p-value of 2^-4 = "
                        "0.0625, not below the 0.05 a survivor must reach (alpha 0.05 / 1 "
                        "candidates / 1 looks); this race needs at least 5 validation "
                        "sequences"));
  // The default of 5 candidates over 5 looks needs 9.
  EXPECT_THAT(file_error(with_steps("  - validate: {sequences: [val, val-b, val-c, val-d]}\n")),
              HasSubstr("this race needs at least 9 validation sequences"));
  EXPECT_THAT(file_error(with_steps(race_of("val", "repeats: 1"))),
              HasSubstr("a race on 1 validation sequence cannot succeed"));
  EXPECT_THAT(file_error(with_steps(race_of("val", "repeats: {min: 9, max: 3}"))),
              HasSubstr("repeats: min 9 is above max 3"));
  EXPECT_THAT(
      file_error(with_steps(race_of("val", "repeats: 12, require_eq_4_1: maybe"))),
      HasSubstr("/tmp/s.yaml:18:78: steps[3].validate.require_eq_4_1: must be true or false "
                "(got 'maybe')"));
}

TEST(StudyFileValidate, RecommendBeforeTheRaceSaysWhatToRun) {
  const auto file = studyfile::parse_study_file(
      with_steps(race_of("val, val-b, val-c, val-d, train-late")), "/tmp/s.yaml");
  auto storage = storage::open_storage("sqlite::memory:");
  storage->open_study("s");
  try {
    recommend(file, collect_results(file, *storage));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the validate step 'validate' has not run"));
    EXPECT_THAT(e.what(), HasSubstr("slamtune study run /tmp/s.yaml --resume"));
  }
  const auto no_race = studyfile::parse_study_file(with_steps(""), "/tmp/s.yaml");
  try {
    recommend(no_race, collect_results(no_race, *storage));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the study has no validate step"));
  }
}

}  // namespace
}  // namespace slamtune::method
