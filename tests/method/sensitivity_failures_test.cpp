// A parameter that crashes the SLAM at some values is the most sensitive of all, even when its
// successful runs show no trend (issue 19: ORB-SLAM2 crashed at scaleFactor 1.5 and 1.95, rho
// came out "undefined" and the verdict "not significant"). The model's "c" has no effect on ATE
// and crashes at c >= 1.8.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "core/input_error.hpp"
#include "method/pipeline.hpp"
#include "model_executor.hpp"

namespace slamtune::method {
namespace {

using ::testing::HasSubstr;

const std::string kStudy = R"(study: crashes
seed: 5
target: {kind: stvo}
sequences:
  train: /data/train
space:
  a: {type: float, default: 1.0, min: 0.5, max: 1.8}
steps:
  - sensitivity: {sequence: train, repeats: 3, top: 2, placebo: placebo, rank_by: failure_aware,
                  drop_failing_values: true}
  - train: {name: rs, sequences: [train], optimizer: {kind: random}, budget: {runs: 40}}
)";

exec::StudyInputs setup() {
  exec::StudyInputs s;
  s.space.add(Parameter::thesis("a", ParamType::kFloat, ParamValue{1.0}));
  s.space.add(Parameter::thesis("c", ParamType::kFloat, ParamValue{1.0}));
  s.placebo = Parameter::thesis("placebo", ParamType::kFloat, ParamValue{1.0});
  s.sequences["train"] = {"train", "/data/train", 0, 100, 100};
  return s;
}

TEST(SensitivityFailures, AParameterThatCrashesIsRankedSensitiveAndItsFailingValuesAreDropped) {
  const auto file = studyfile::parse_study_file(kStudy, "/tmp/crashes.yaml");
  auto storage = storage::open_storage("sqlite::memory:");
  testing::ModelExecutor model(*storage);
  std::ostringstream log;
  Pipeline pipeline(file, setup(), *storage, model, log, false);
  pipeline.run();
  const auto results = collect_results(file, *storage);
  ASSERT_TRUE(results.sensitivity);
  const auto& influences = results.sensitivity->influences;
  const auto find = [&](const std::string& name) {
    return *std::find_if(influences.begin(), influences.end(),
                         [&](const auto& p) { return p.parameter == name; });
  };
  const auto c = find("c");
  // 21 thesis values on [0.5, 2]: 1.85, 1.925 and 2.0 crash.
  EXPECT_EQ(c.values.size(), 21u);
  EXPECT_EQ(c.failing_values, 3u);
  EXPECT_EQ(c.verdict(), "fails at 3 of 21 values");
  EXPECT_FALSE(c.significant);  // the thesis's rho on successful runs sees nothing
  EXPECT_LT(c.failure_aware.p_value, 0.01);
  EXPECT_GT(c.failure_aware.rho, 0.3);
  EXPECT_NEAR(c.values.back().failure_rate(), 1.0, 1e-12);
  // Ranked by the failure-aware rho, c comes before the placebo and is selected for training.
  EXPECT_LT(c.rank, find("placebo").rank);
  EXPECT_TRUE(c.selected);
  EXPECT_EQ(find("placebo").failing_values, 0u);
  EXPECT_EQ(find("placebo").verdict(), "not significant");
  // Training never meets a value that crashed in the sweep.
  ASSERT_EQ(results.trains.size(), 1u);
  for (const auto& trial : results.trains[0].trials) {
    ASSERT_TRUE(trial.config.contains("c"));
    EXPECT_LT(to_double(trial.config.at("c")), 1.8);
    EXPECT_TRUE(trial.objective.has_value()) << trial.failure;
  }
  EXPECT_THAT(log.str(), HasSubstr("[rs] c: dropped the values whose sensitivity runs failed "
                                   "(1.85, 1.925, 2.0); tuning 18 values that never failed"));
}

TEST(SensitivityFailures, UnknownRankByIsAnErrorNamingTheChoices) {
  std::string text = kStudy;
  text.replace(text.find("failure_aware"), std::string("failure_aware").size(), "crashes");
  try {
    studyfile::parse_study_file(text, "/tmp/crashes.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/tmp/crashes.yaml:9:83: steps[0].sensitivity.rank_by: must be "
                                    "one of rho, failure_aware (got 'crashes')"));
  }
}

}  // namespace
}  // namespace slamtune::method
