// The schema checker's wording: each problem located to line and column, named by its key
// path, saying what the value must be; unknown keys get the nearest allowed key.
#include "core/yaml_schema.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/input_error.hpp"

namespace slamtune {
namespace {

using ::testing::HasSubstr;

const nlohmann::json kSchema = nlohmann::json::parse(R"({
  "type": "object", "additionalProperties": false, "required": ["study"],
  "properties": {
    "study": {"type": "string"},
    "seed": {"type": "integer", "minimum": 0},
    "alpha": {"type": "number", "exclusiveMinimum": 0, "exclusiveMaximum": 1, "x-hint": "the test's level"},
    "names": {"anyOf": [{"type": "string"}, {"type": "array", "items": {"type": "string"}}]},
    "steps": {"type": "array", "items": {"$ref": "#/definitions/step"}}
  },
  "definitions": {
    "step": {"type": "object", "maxProperties": 1, "additionalProperties": false,
             "properties": {"train": {"$ref": "#/definitions/train"}}},
    "train": {"type": "object", "additionalProperties": false, "required": ["budget"],
              "properties": {"budget": {"type": "object", "additionalProperties": false,
                                        "properties": {"runs": {"type": "integer", "minimum": 1}}},
                             "name": {"type": "string"}}}
  }
})");

std::vector<SchemaProblem> problems_of(const std::string& yaml) {
  const YamlSchema schema(kSchema);
  return schema.problems(locate_yaml(YAML::Load(yaml), "s.yaml"));
}

TEST(YamlSchema, AcceptsAValidDocument) {
  EXPECT_TRUE(problems_of("study: a\nseed: 3\nalpha: 0.5\nnames: [x, y]\n"
                          "steps:\n  - train:\n      budget: {runs: 4}\n")
                  .empty());
}

TEST(YamlSchema, NamesLineColumnPathAndWhatTheValueMustBe) {
  const auto found = problems_of("study: a\nseed: abc\n");
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].at.line, 2u);
  EXPECT_EQ(found[0].at.column, 7u);
  EXPECT_EQ(found[0].message, "seed: must be a whole number >= 0 (got 'abc')");
}

TEST(YamlSchema, ReportsTheInnermostProblemOfANestedValue) {
  const auto found = problems_of("study: a\nsteps:\n  - train:\n      budget:\n        runs: 0\n");
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].at.line, 5u);
  EXPECT_EQ(found[0].path, "steps[0].train.budget.runs");
  EXPECT_THAT(found[0].message, HasSubstr("must be a whole number >= 1 (got 0)"));
}

TEST(YamlSchema, AnUnknownKeyGetsTheNearestAllowedOne) {
  const auto found = problems_of(
      "study: a\nsteps:\n  - train:\n      bugdet: {runs: 3}\n      budget: {runs: 3}\n");
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].at.line, 4u);
  EXPECT_EQ(found[0].at.column, 7u);
  EXPECT_THAT(found[0].message,
              HasSubstr("unknown key 'bugdet' in steps[0].train; did you mean 'budget'?"));
  EXPECT_THAT(found[0].message, HasSubstr("(allowed: budget, name)"));
  // Far from every allowed key: no guess.
  EXPECT_THAT(problems_of("study: a\nzzzzzz: 1\n")[0].message,
              ::testing::Not(HasSubstr("did you mean")));
}

TEST(YamlSchema, AMissingKeyIsNamedWithItsMapping) {
  const auto found = problems_of("study: a\nsteps:\n  - train:\n      name: t\n");
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].at.line, 4u);
  EXPECT_THAT(found[0].message, HasSubstr("steps[0].train needs 'budget' (a mapping"));
  EXPECT_THAT(problems_of("seed: 1\n")[0].message, HasSubstr("the file needs 'study'"));
}

// Weak types, as slamtune always read its files: a quoted "3" is a number. (A plain 10 is not
// text: the schemas list the number types where a word may be one, as in a command's argv.)
TEST(YamlSchema, AQuotedNumberIsANumber) {
  EXPECT_TRUE(problems_of("study: a\nseed: \"3\"\n").empty());
  EXPECT_FALSE(problems_of("study: 10\n").empty());
  EXPECT_THAT(problems_of("study: a\nseed: \"three\"\n")[0].message, HasSubstr("(got 'three')"));
}

TEST(YamlSchema, AHintFollowsTheProblem) {
  EXPECT_THAT(
      problems_of("study: a\nalpha: 2\n")[0].message,
      HasSubstr("alpha: must be a number strictly between 0 and 1 (got 2): the test's level"));
}

TEST(YamlSchema, ABadItemOfAListIsReportedAtTheItem) {
  const auto found = problems_of("study: a\nnames:\n  - x\n  - [y]\n");
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].at.line, 4u);
  EXPECT_EQ(found[0].path, "names[1]");
}

TEST(YamlSchema, CheckThrowsAnInputErrorWithFileLineAndColumn) {
  const YamlSchema schema(kSchema);
  try {
    schema.check(locate_yaml(YAML::Load("study: a\nseed: -1\n"), "s.yaml"), "s.yaml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2u);
    EXPECT_THAT(e.what(), HasSubstr("s.yaml:2:7: seed: must be a whole number >= 0 (got -1)"));
  }
}

TEST(YamlSchema, KeyPathsAndClosestNames) {
  EXPECT_EQ(key_path("/steps/2/train/budget"), "steps[2].train.budget");
  EXPECT_EQ(key_path("/a~1b/c~0d"), "a/b.c~d");
  EXPECT_EQ(key_path(""), "");
  EXPECT_EQ(closest_name("bugdet", {"budget", "seed"}), "budget");
  EXPECT_EQ(closest_name("sede", {"budget", "seed"}), "seed");
  EXPECT_EQ(closest_name("xyz", {"budget", "seed"}), "");
}

TEST(LocatedYaml, TypesPlainScalarsAndKeepsQuotedOnesText) {
  const auto doc =
      locate_yaml(YAML::Load("a: 3\nb: 0.5\nc: true\nd: \"4\"\ne: ~\nf: 00\ng: word\n"), "x");
  EXPECT_EQ(doc.value["a"], 3);
  EXPECT_EQ(doc.value["b"], 0.5);
  EXPECT_EQ(doc.value["c"], true);
  EXPECT_EQ(doc.value["d"], "4");
  EXPECT_TRUE(doc.value["e"].is_null());
  EXPECT_EQ(doc.value["g"], "word");
  EXPECT_EQ(doc.key_at("/b").line, 2u);
  EXPECT_EQ(doc.value_at("/e").line, 5u);  // a null value is where its key is
}

// The study-file fuzzer's finding: two `steps:` keys, the schema checking the last and the
// parser reading the first.
TEST(LocatedYaml, RefusesAKeyGivenTwiceNamingBothLines) {
  try {
    locate_yaml(YAML::Load("study: s\nsteps: [a]\nseed: 1\nsteps: [b]\n"), "d.yaml");
    FAIL() << "a duplicated key accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "d.yaml:4:1: 'steps' is given twice (first on line 2): keep one");
  }
  EXPECT_THROW(locate_yaml(YAML::Load("a: {b: 1, b: 2}\n"), "d.yaml"), InputError);
  EXPECT_NO_THROW(locate_yaml(YAML::Load("a: {b: 1}\nc: {b: 2}\n"), "d.yaml"));
}

TEST(LocatedYaml, RefusesAMappingAsAKey) {
  EXPECT_THROW(locate_yaml(YAML::Load("{a: 1, {b: 2}: 3}"), "x"), InputError);
}

// valijson counts a string's characters assuming UTF-8 and reads past the string on a long run of
// continuation bytes (the fuzz_target_spec finding): such text is refused first, where it is.
TEST(LocatedYaml, RefusesTextThatIsNotUtf8NamingLineAndByte) {
  const std::string text = "name: ok\nexecutable: /opt/S" + std::string(40, '\xa2') + "ter\n";
  try {
    locate_yaml(YAML::Load(text), "t.yaml");
    FAIL() << "accepted text that is not UTF-8";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("t.yaml:2:"), std::string::npos) << what;
    EXPECT_NE(what.find("0xA2 after '/opt/S'"), std::string::npos) << what;
    EXPECT_NE(what.find("UTF-8"), std::string::npos) << what;
  }
  // A key too, and valid multi-byte text is kept.
  EXPECT_THROW(locate_yaml(YAML::Load("k\xa2y: 1\n"), "t.yaml"), InputError);
  EXPECT_EQ(locate_yaml(YAML::Load("name: caf\xc3\xa9\n"), "t.yaml").value["name"], "caf\xc3\xa9");
}

}  // namespace
}  // namespace slamtune
