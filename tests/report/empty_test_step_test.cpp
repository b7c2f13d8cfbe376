// A test step with no candidate says why instead of showing empty tables: the race before it
// kept the default, nothing passed eq. 4.1, or it has not run.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "report/study_sections.hpp"

namespace slamtune::report {
namespace {

using ::testing::HasSubstr;

const std::string kStudy = R"(study: empty-test
target: {kind: stvo}
sequences:
  train: /data/train
  v1: /data/v1
  v2: /data/v2
  v3: /data/v3
  v4: /data/v4
  v5: /data/v5
  test-a: /data/test-a
space:
  a: {type: float, default: 1.0, min: 0.5, max: 2.0}
steps:
  - baseline: {sequences: [train, test-a], repeats: 4}
  - train: {sequences: [train], optimizer: {kind: random}, budget: {runs: 10}}
  - select: {top: 1, fallback: best}
  - validate: {name: race, sequences: [v1, v2, v3, v4, v5], candidates: 1, repeats: 4}
  - test: {name: full, sequences: [test-a], repeats: 4}
)";

method::TestResult empty_test() {
  method::TestResult test;
  test.name = "full";
  test.repeats = 4;
  test.references.push_back(method::DefaultInterval{"test-a"});
  return test;
}

TEST(EmptyTestStep, SaysTheRaceKeptTheDefaultInsteadOfShowingEmptyTables) {
  const auto file = studyfile::parse_study_file(kStudy, "/tmp/empty.yaml");
  method::StudyResults results;
  method::ValidationResult race;
  race.name = "race";
  race.sequences = {"v1", "v2", "v3", "v4", "v5"};
  race.done = true;
  results.validations.push_back(race);
  const auto section = test_section(file, results, empty_test(), {"/tmp", false});
  EXPECT_TRUE(section.tables.empty());
  EXPECT_TRUE(section.figures.empty());
  ASSERT_EQ(section.paragraphs.size(), 1u);
  EXPECT_EQ(section.paragraphs[0],
            "Nothing was tested: the validation race 'race' kept the default (no candidate beat "
            "it with evidence across its 5 sequences), so there is no candidate to measure on "
            "these sequences; the default's own runs on them are in the baseline table.");
  // Before the race has finished, it says so instead.
  results.validations[0].done = false;
  EXPECT_THAT(why_nothing_was_tested(file, results, empty_test()),
              HasSubstr("the validation race 'race' before it has not finished"));
  results.validations.clear();
  EXPECT_THAT(why_nothing_was_tested(file, results, empty_test()),
              HasSubstr("the validation race 'race' before it has not run"));
}

TEST(EmptyTestStep, WithoutARaceAnEmptySelectionIsTheReason) {
  std::string text = kStudy;
  text.replace(text.find("  - validate:"), text.find("  - test:") - text.find("  - validate:"), "");
  text.replace(text.find("fallback: best"), 14, "fallback: none");
  const auto file = studyfile::parse_study_file(text, "/tmp/empty.yaml");
  method::StudyResults results;
  results.selection = std::vector<method::SelectedConfig>{};
  EXPECT_THAT(why_nothing_was_tested(file, results, empty_test()),
              HasSubstr("no trained config passed eq. 4.1"));
}

}  // namespace
}  // namespace slamtune::report
