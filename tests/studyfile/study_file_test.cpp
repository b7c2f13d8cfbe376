#include "studyfile/study_file.hpp"

#include <gtest/gtest.h>

#include <string>

#include "core/input_error.hpp"

namespace slamtune::studyfile {
namespace {

const std::string kValid = R"(study: demo
seed: 7
workers: 2
target: {kind: stvo, timeout: 60s}
sequences:
  train: {path: data/train, frames: "0:100"}
  test-a: data/test-a
space:
  stvo.fast.threshold: {rule: thesis}
steps:
  - baseline: {sequences: [train, test-a], repeats: 10}
  - sensitivity: {sequence: train, repeats: 2, top: 1, placebo: stvo.placebo}
  - train: {name: ga, sequences: [train], optimizer: {kind: ga, population: 4},
            budget: {runs: 40, time: 2m}}
  - select: {top: 3}
  - test: {sequences: [test-a]}
)";

StudyFile parse(const std::string& text) {
  return parse_study_file(text, "/tmp/study.yaml");
}

void expect_error(const std::string& text, std::size_t line, const std::string& fragment) {
  try {
    parse(text);
    FAIL() << "expected InputError containing " << fragment;
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "/tmp/study.yaml");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(StudyFile, ReadsEveryStep) {
  const auto study = parse(kValid);
  EXPECT_EQ(study.name, "demo");
  EXPECT_EQ(study.storage, "sqlite:/tmp/demo.db");
  EXPECT_EQ(study.seed, 7u);
  EXPECT_EQ(study.workers, 2u);
  ASSERT_EQ(study.sequences.size(), 2u);
  EXPECT_EQ(study.sequences[0].path, "/tmp/data/train");
  EXPECT_EQ(study.sequences[0].frames, "0:100");
  ASSERT_EQ(study.steps.size(), 5u);
  const auto& train = std::get<TrainStep>(study.steps[2]);
  EXPECT_EQ(train.name, "ga");
  EXPECT_EQ(*train.budget.runs, 40u);
  EXPECT_DOUBLE_EQ(*train.budget.seconds, 120.0);
  EXPECT_EQ(std::get<SensitivityStep>(study.steps[1]).placebo, "stvo.placebo");
  EXPECT_EQ(std::get<TestStep>(study.steps[4]).repeats, 1u);
  EXPECT_EQ(step_name(study.steps[2]), "ga");
  EXPECT_EQ(study.step_lines[4], 16u);
}

TEST(StudyFile, UnknownKeysAreNamedWithTheirLine) {
  expect_error(replace(kValid, "seed: 7", "sead: 7"), 2, "unknown key 'sead'");
  expect_error(replace(kValid, "repeats: 10}", "repeat: 10}"), 11, "unknown key 'repeat'");
  expect_error(replace(kValid, "- select:", "- choose:"), 15, "unknown step 'choose'");
}

// A key that is one edit from an allowed one is named as the likely meaning, wherever it is:
// the file, a step, an optimiser (whose keys depend on its kind), a space entry, an inline target.
TEST(StudyFile, ATypoInAKeyGetsDidYouMean) {
  expect_error(replace(kValid, "seed: 7", "sead: 7"), 2, "did you mean 'seed'?");
  expect_error(replace(kValid, "repeats: 10}", "repeat: 10}"), 11,
               "unknown key 'repeat' in steps[0].baseline; did you mean 'repeats'?");
  expect_error(replace(kValid, "population: 4", "populaton: 4"), 13,
               "unknown key 'populaton' in steps[2].train.optimizer; did you mean 'population'?");
  expect_error(replace(kValid, "{rule: thesis}", "{rule: thesis, pionts: 5}"), 9,
               "unknown key 'pionts' in space.stvo.fast.threshold; did you mean 'points'?");
  expect_error(replace(kValid, "timeout: 60s", "timout: 60s"), 4,
               "unknown key 'timout' in target; did you mean 'timeout'?");
}

TEST(StudyFile, AnOptimisersKeysDependOnItsKind) {
  expect_error(replace(kValid, "kind: ga, population: 4", "kind: random, population: 4"), 13,
               "unknown key 'population' in steps[2].train.optimizer");
  expect_error(replace(kValid, "kind: ga, population: 4", "kind: ga, population: 6"), 13,
               "steps[2].train.optimizer.population: must be a whole number >= 4");
  expect_error(
      replace(kValid, "kind: ga, population: 4", "kind: gaa"), 13,
      "steps[2].train.optimizer.kind: must be one of grid, random, ga, hyperband, tpe, bohb");
}

TEST(StudyFile, AWrongValueIsNamedWithLineColumnAndWhatItMustBe) {
  try {
    parse(replace(kValid, "workers: 2", "workers: many"));
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3u);
    EXPECT_NE(std::string(e.what()).find(
                  "/tmp/study.yaml:3:10: workers: must be a whole number >= 1 (got 'many')"),
              std::string::npos)
        << e.what();
  }
  expect_error(replace(kValid, "repeats: 2, top: 1", "repeats: 2, top: -1"), 12,
               "steps[1].sensitivity.top: must be a whole number >= 0 (got -1)");
  expect_error(replace(kValid, "{sequences: [test-a]}", "{sequences: [test-a], level: 1.5}"), 16,
               "level: must be a number strictly between 0 and 1 (got 1.5)");
}

// What the schema allows but the study cannot use is said by the code that knows why.
TEST(StudyFile, ASchemaValidFileTheStudyCannotUseGetsItsOwnReason) {
  expect_error(replace(kValid, "test: {sequences: [test-a]}", "test: {sequences: [train]}"), 16,
               "test sequence 'train' is 'train', which tunes the parameters");
  expect_error(replace(kValid, "budget: {runs: 40, time: 2m}", "budget: {time: 2 weeks}"), 14,
               "'budget.time': '2 weeks' is not a duration");
}

// A mapping where a key should be (`{name: rs, {kind: random}}`, a forgotten `optimizer:`) is
// an error naming the line; it ended slamtune with yaml-cpp's uncaught bad conversion (found by
// the study-file fuzz harness).
TEST(StudyFile, AMappingInPlaceOfAKeyIsNamedWithItsLine) {
  expect_error(replace(kValid, "- select:", "- select: {{kind: random}: 1}\n  - choose:"), 15,
               "a key must be a name, not a list or mapping");
}

TEST(StudyFile, EmptyTestSetAndZeroBudgetAreRefused) {
  expect_error(
      replace(kValid, "test: {sequences: [test-a]}", "test: {sequences: []}"), 16,
      "steps[4].test.sequences: must be a name or a non-empty list of names (got an empty list)");
  expect_error(replace(kValid, "budget: {runs: 40, time: 2m}", "budget: {runs: 0}"), 14,
               "steps[2].train.budget.runs: must be a whole number >= 1 (got 0)");
  expect_error(replace(kValid, "budget: {runs: 40, time: 2m}", "budget: {time: 0s}"), 14,
               "'budget.time' must be positive");
  expect_error(
      replace(kValid, "budget: {runs: 40, time: 2m}", "budget: {}"), 14,
      "steps[2].train.budget: must be a mapping with runs: N (> 0) and/or time: 10m (got an "
      "empty mapping)");
}

TEST(StudyFile, StepsMustReferToDefinedSequencesAndEarlierSteps) {
  expect_error(replace(kValid, "test: {sequences: [test-a]}", "test: {sequences: [test-b]}"), 16,
               "sequence 'test-b' is not defined");
  expect_error(
      replace(kValid, "sequences: [train, test-a], repeats", "sequences: [train], repeats"), 16,
      "add it to an earlier baseline step");
  expect_error(replace(kValid, "  - select: {top: 3}\n", ""), 15, "earlier select step");
}

TEST(StudyFile, MissingKeysAndBadYaml) {
  expect_error(replace(kValid, "study: demo\n", ""), 1,
               "the file needs 'study' (a non-empty name without spaces or slashes)");
  expect_error("study: [unclosed", 1, "");
}

}  // namespace
}  // namespace slamtune::studyfile
