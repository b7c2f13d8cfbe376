// Importance with interactions through a whole study: a model target where one parameter
// matters by itself, one only through a product with another, and one only crashes. fANOVA
// must find each, the failures must get their own decomposition, and the verdict must say
// that the parameter Spearman's sweep cannot see matters through its interaction.
#include "method/step_importance.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "core/input_error.hpp"
#include "method/pipeline.hpp"

namespace slamtune::method {
namespace {

using ::testing::HasSubstr;

// log ATE = log 0.1 + 0.8 (a - 1) + 1.2 (u - 1.25)(v - 1) + noise(0.02), and a crash when
// c >= 1.8. Every parameter takes the thesis rule's 21 values on [0.5, 2] around its default
// 1, so the space's centre is 1.25:
//   - a matters by itself;
//   - u only through the product: with v at its default 1 (Spearman's sweep) u does nothing;
//     over the space (u - 1.25)(v - 1) = u'v' + 0.25 u' (u', v' centred), so u has a small
//     main effect and the pair most of the variance: Var 0.8 a = 0.64 x 0.1875 = 0.12,
//     Var 1.2 u'v' = 1.44 x 0.1875^2 = 0.051, Var 0.3 u' = 0.017 (a uniform on [0.5, 2] has
//     variance 1.5^2 / 12 = 0.1875): fractions a 0.64, u x v 0.27, u 0.09;
//   - v has no main effect over the space, though its sweep (u at 1) moves ATE;
//   - c has no effect on ATE and decides every failure.
class ProductModel : public exec::RunExecutor {
 public:
  explicit ProductModel(storage::Storage& storage) : storage_(storage) {}
  bool execute(storage::StudyId study, const std::string& step) override {
    const auto worker = storage_.register_worker(study);
    while (const auto run = storage_.claim_run(study, worker.id, step)) {
      const auto trial = storage_.trial(run->trial);
      storage_.finish_run(run->id, worker.id, model(trial.config, run->spec.seed));
    }
    storage_.unregister_worker(worker.id);
    return true;
  }

 private:
  static double number(const Config& config, const std::string& name) {
    const auto it = config.find(name);
    return it == config.end() ? 1.0 : to_double(it->second);
  }
  static storage::RunResultRecord model(const Config& config, std::uint64_t seed) {
    storage::RunResultRecord result;
    result.wall_seconds = 0.1;
    if (number(config, "c") >= 1.8) {
      result.outcome = target::Outcome::crashed;
      result.cause = "killed by SIGSEGV";
      return result;
    }
    Rng rng(seed);
    std::normal_distribution<double> noise(0.0, 0.02);
    const double a = number(config, "a"), u = number(config, "u"), v = number(config, "v");
    result.outcome = target::Outcome::ok;
    result.metrics = {
        {"ate_rmse", 0.1 * std::exp(0.8 * (a - 1) + 1.2 * (u - 1.25) * (v - 1) + noise(rng))}};
    return result;
  }
  storage::Storage& storage_;
};

const std::string kStudy = R"(study: product
seed: 3
target: {kind: stvo}
sequences:
  train: /data/train
space:
  a: {type: float, default: 1.0, min: 0.5, max: 2.0}
steps:
  - sensitivity: {sequence: train, repeats: 2, top: 0}
  - train: {name: rs, sequences: [train], optimizer: {kind: random}, budget: {runs: 1000},
            parameters: space}
)";

class StudyImportance : public ::testing::Test {
 protected:
  void SetUp() override {
    file = studyfile::parse_study_file(kStudy, "/tmp/product.yaml");
    storage = storage::open_storage("sqlite::memory:");
    ProductModel model(*storage);
    exec::StudyInputs setup;
    for (const auto* name : {"a", "u", "v", "c"}) {
      setup.space.add(Parameter::thesis(name, ParamType::kFloat, ParamValue{1.0}));
    }
    setup.sequences["train"] = {"train", "/data/train", 0, 100, 100};
    std::ostringstream log;
    Pipeline(file, setup, *storage, model, log, false).run();
    results = collect_results(file, *storage);
  }

  studyfile::StudyFile file;
  std::unique_ptr<storage::Storage> storage;
  StudyResults results;
};

double main_share(const analysis::VarianceShares& shares, const std::string& parameter) {
  return shares.main_effect(parameter)->fraction.mean;
}

double pair_share(const analysis::VarianceShares& shares, const std::string& x,
                  const std::string& y) {
  for (const auto& e : shares.interactions) {
    if ((e.parameter == x && e.with == y) || (e.parameter == y && e.with == x)) {
      return e.fraction.mean;
    }
  }
  ADD_FAILURE() << "no pair " << x << " x " << y;
  return 0.0;
}

TEST_F(StudyImportance, FindsTheMainEffectTheInteractionAndWhatCrashes) {
  const auto importance = method::study_importance(file, results, "");
  EXPECT_EQ(importance.step, "rs");
  EXPECT_TRUE(importance.recorded_space);  // the pipeline stored the space it tuned
  EXPECT_EQ(importance.trials, 1000u);
  EXPECT_EQ(importance.left_out, 0u);
  // 3 of the 21 values of c crash: about 143 trials.
  EXPECT_GT(importance.failed, 100u);
  EXPECT_LT(importance.failed, 190u);
  const auto& ate = importance.ate;
  ASSERT_TRUE(ate.decomposed()) << ate.unavailable;
  EXPECT_EQ(ate.points, importance.trials - importance.failed);  // failures are not numbers
  // With 850 points a forest fits the product coarsely: the pair comes out near 0.19 of its
  // 0.27 (0.26 with 20,000 points), and pairs that do not exist near 0.015.
  EXPECT_NEAR(main_share(ate, "a"), 0.64, 0.08);
  EXPECT_NEAR(main_share(ate, "u"), 0.09, 0.04);
  EXPECT_GT(pair_share(ate, "u", "v"), 0.12);
  EXPECT_GT(pair_share(ate, "u", "v"), main_share(ate, "u") + main_share(ate, "v"));
  EXPECT_EQ(analysis::largest_first(ate.interactions).front()->label(), "u x v");
  EXPECT_LT(main_share(ate, "v"), 0.05);
  EXPECT_LT(main_share(ate, "c"), 0.03);
  for (const auto* other : {"a", "u", "v"}) EXPECT_LT(pair_share(ate, "c", other), 0.03);
  EXPECT_LT(pair_share(ate, "a", "u"), 0.03);
  EXPECT_LT(pair_share(ate, "a", "v"), 0.03);
  EXPECT_GT(ate.explained(), 0.9);
  for (const auto& e : ate.main_effects) EXPECT_GE(e.fraction.std, 0.0);

  const auto& failure = importance.failure;
  ASSERT_TRUE(failure.decomposed()) << failure.unavailable;
  EXPECT_EQ(failure.points, importance.trials);
  EXPECT_GT(main_share(failure, "c"), 0.8);
  for (const auto* other : {"a", "u", "v"}) EXPECT_LT(main_share(failure, other), 0.05);
}

TEST_F(StudyImportance, ALargeStepIsDecomposedOnARandomSubsetWithTheSameAnswer) {
  analysis::ImportanceOptions options;
  options.max_points = 400;  // of 1,000 trials, about 850 successful
  const auto importance = method::study_importance(file, results, "", options);
  EXPECT_EQ(importance.trials, 1000u);
  ASSERT_TRUE(importance.ate.decomposed()) << importance.ate.unavailable;
  EXPECT_EQ(importance.ate.points, 400u);
  EXPECT_NE(importance.ate.response.find("(a random 400 of them)"), std::string::npos)
      << importance.ate.response;
  EXPECT_EQ(importance.failure.points, 400u);
  // The same ranking as on every trial (FindsTheMainEffect...), with a coarser fit.
  EXPECT_NEAR(main_share(importance.ate, "a"), 0.64, 0.12);
  EXPECT_EQ(analysis::largest_first(importance.ate.interactions).front()->label(), "u x v");
  EXPECT_GT(main_share(importance.failure, "c"), 0.7);
  // The subset depends on the seed only: the same call gives the same fractions.
  const auto again = method::study_importance(file, results, "", options);
  EXPECT_EQ(main_share(again.ate, "a"), main_share(importance.ate, "a"));
}

TEST_F(StudyImportance, TheVerdictSaysWhatTheSweepMissed) {
  ASSERT_TRUE(results.sensitivity);
  const auto importance = method::study_importance(file, results, "rs");
  const auto verdicts = analysis::importance_verdicts(importance, results.sensitivity->influences);
  std::string text;
  for (const auto& v : verdicts) text += v + "\n";
  EXPECT_THAT(text, HasSubstr("u: no significant one-at-a-time effect"));
  EXPECT_THAT(text, HasSubstr("matters through an interaction with v"));
  // a is found by both; c's sweep failed too, so neither disagrees.
  EXPECT_THAT(text, ::testing::Not(HasSubstr("a: ")));
  EXPECT_THAT(text, ::testing::Not(HasSubstr("c: ")));
}

TEST_F(StudyImportance, TextAndJsonListTheSameEffects) {
  const auto importance = method::study_importance(file, results, "rs");
  std::string text;
  for (const auto& line : analysis::importance_lines(importance)) text += line + "\n";
  EXPECT_THAT(text, HasSubstr("importance of train step 'rs' (random): 1000 finished"));
  EXPECT_THAT(text, HasSubstr("u x v"));
  EXPECT_THAT(text, HasSubstr("failures: whether each of the 1000 trials failed"));
  const auto j = to_json(importance);
  EXPECT_EQ(j["step"], "rs");
  EXPECT_EQ(j["space"], "recorded");
  EXPECT_EQ(j["ate"]["main_effects"].size(), 4u);
  EXPECT_EQ(j["ate"]["interactions"].size(), 6u);
  EXPECT_EQ(j["ate"]["interactions"][0]["parameters"], nlohmann::json({"u", "v"}));
  EXPECT_EQ(j["failure"]["main_effects"][0]["parameter"], "c");
  EXPECT_TRUE(j["failure"]["unavailable"].is_null());
}

TEST_F(StudyImportance, BadInputSaysWhatToDo) {
  try {
    method::study_importance(file, results, "ga");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'ga' is not a train step of /tmp/product.yaml"));
    EXPECT_THAT(e.what(), HasSubstr("its train steps: rs"));
  }
  StudyResults few = results;
  few.trains.front().trials.resize(6);
  try {
    method::study_importance(file, few, "rs");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/tmp/product.yaml:"));
    EXPECT_THAT(e.what(),
                HasSubstr("6 finished full-fidelity trials; importance needs at least 10"));
    EXPECT_THAT(e.what(), HasSubstr("--resume"));
  }
}

TEST(TrainStepImportance, WithoutARecordedSpaceTheTrialsGiveTheScales) {
  // A study stored before spaces were recorded: a categorical and an int parameter, ATE set by
  // the category alone; one category crashes.
  TrainResult train;
  train.name = "old";
  train.optimizer = "random";
  Rng rng(2);
  const std::vector<std::string> modes = {"fast", "slow", "wide"};
  for (int t = 0; t < 120; ++t) {
    TrainTrialView trial;
    trial.finished = true;
    const auto& mode = modes[static_cast<std::size_t>(t) % 3];
    trial.config = {{"mode", ParamValue{mode}},
                    {"k", ParamValue{static_cast<std::int64_t>(rng() % 9)}}};
    if (mode != "wide") trial.objective = mode == "fast" ? 0.1 : 0.3;
    train.trials.push_back(trial);
  }
  const auto importance = method::train_step_importance(train);
  EXPECT_FALSE(importance.recorded_space);
  EXPECT_EQ(importance.parameters, (std::vector<std::string>{"k", "mode"}));
  EXPECT_EQ(importance.failed, 40u);
  ASSERT_TRUE(importance.ate.decomposed());
  EXPECT_GT(main_share(importance.ate, "mode"), 0.95);
  ASSERT_TRUE(importance.failure.decomposed());
  EXPECT_GT(main_share(importance.failure, "mode"), 0.95);
}

TEST(TrainStepImportance, NothingToDecomposeSaysWhy) {
  TrainResult train;
  train.name = "calm";
  for (int t = 0; t < 12; ++t) {
    TrainTrialView trial;
    trial.finished = true;
    trial.config = {{"x", ParamValue{0.1 * t}}};
    trial.objective = 1.0 + 0.01 * t;
    train.trials.push_back(trial);
  }
  const auto importance = method::train_step_importance(train);
  EXPECT_TRUE(importance.ate.decomposed());
  EXPECT_EQ(importance.failure.unavailable, "no trial failed");
  train.trials.resize(4);
  EXPECT_THAT(method::train_step_importance(train).ate.unavailable,
              HasSubstr("4 finished full-fidelity trials; at least 10 are needed"));
}

}  // namespace
}  // namespace slamtune::method
