// The study file's schema: it compiles with its parts, every example of the project passes it
// (and the parser),
// and what it calls a key's default is what the parser builds when the key is left out.
#include "studyfile/study_file_schema.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/located_yaml.hpp"
#include "studyfile/study_file.hpp"
#include "target/target_file_schema.hpp"

namespace slamtune::studyfile {
namespace {

const std::filesystem::path kExamples = std::filesystem::path(SLAMTUNE_SOURCE_DIR) / "examples";

TEST(StudyFileSchema, EveryExamplePassesItsSchema) {
  std::size_t checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kExamples)) {
    if (entry.path().extension() != ".yaml") continue;
    const auto source = entry.path().string();
    const auto doc = locate_yaml(YAML::LoadFile(source), source);
    const auto& schema =
        entry.path().filename() == "stvo.yaml" ? target::target_file_schema() : study_file_schema();
    const auto problems = schema.problems(doc);
    EXPECT_TRUE(problems.empty()) << source << ":" << problems.front().at.line << ": "
                                  << problems.front().message;
    // And the parser's own checks, those no schema can say (step order, held-out sequences, a
    // race and a test that can reach significance).
    if (entry.path().filename() != "stvo.yaml") {
      try {
        load_study_file(entry.path());
      } catch (const std::exception& e) {
        ADD_FAILURE() << e.what();
      }
    }
    ++checked;
  }
  EXPECT_GE(checked, 6u);
}

// The defaults the schema documents (docs/usage/study-file.md) are the typed study's.
TEST(StudyFileSchema, ItsDefaultsAreTheParsersDefaults) {
  const auto& schema = study_file_schema_json();
  const auto study = parse_study_file(R"(study: d
target: {kind: stvo}
sequences: {a: a, b: b}
space: {x: {rule: thesis}}
steps:
  - baseline: {sequences: [a, b]}
  - sensitivity: {sequence: a}
  - train: {sequences: [a], optimizer: {kind: random}, budget: {runs: 4}}
  - select:
  - test: {sequences: [b]}
)",
                                      "/tmp/d.yaml");
  const auto& d = schema["definitions"];
  EXPECT_EQ(study.seed, schema["properties"]["seed"]["default"].get<std::uint64_t>());
  EXPECT_EQ(study.workers, schema["properties"]["workers"]["default"].get<std::size_t>());
  const auto& baseline = std::get<BaselineStep>(study.steps[0]);
  EXPECT_EQ(baseline.repeats, d["baseline"]["properties"]["repeats"]["default"].get<std::size_t>());
  EXPECT_DOUBLE_EQ(baseline.level, d["baseline"]["properties"]["level"]["default"].get<double>());
  const auto& sensitivity = std::get<SensitivityStep>(study.steps[1]);
  const auto& sp = d["sensitivity"]["properties"];
  EXPECT_EQ(sensitivity.repeats, sp["repeats"]["default"].get<std::size_t>());
  EXPECT_EQ(sensitivity.top, sp["top"]["default"].get<std::size_t>());
  EXPECT_DOUBLE_EQ(sensitivity.alpha, sp["alpha"]["default"].get<double>());
  EXPECT_EQ(sensitivity.resamples, sp["resamples"]["default"].get<std::size_t>());
  const auto& train = std::get<TrainStep>(study.steps[2]);
  EXPECT_EQ(train.name, d["train"]["properties"]["name"]["default"].get<std::string>());
  EXPECT_EQ(train.repeats, d["train"]["properties"]["repeats"]["default"].get<std::size_t>());
  const auto& test = std::get<TestStep>(study.steps[4]);
  EXPECT_EQ(test.repeats, d["test"]["properties"]["repeats"]["default"].get<std::size_t>());
  ValidateStep validate;
  const auto& vp = d["validate"]["properties"];
  EXPECT_EQ(validate.candidates, vp["candidates"]["default"].get<std::size_t>());
  EXPECT_DOUBLE_EQ(validate.alpha, vp["alpha"]["default"].get<double>());
  const auto& looks = vp["repeats"]["anyOf"][1]["properties"];
  EXPECT_EQ(validate.min_repeats, looks["min"]["default"].get<std::size_t>());
  EXPECT_EQ(validate.max_repeats, looks["max"]["default"].get<std::size_t>());
  EXPECT_EQ(validate.repeats_step, looks["step"]["default"].get<std::size_t>());
  AblationStep ablation;
  EXPECT_EQ(ablation.repeats, d["ablation"]["properties"]["repeats"]["default"].get<std::size_t>());
}

}  // namespace
}  // namespace slamtune::studyfile
