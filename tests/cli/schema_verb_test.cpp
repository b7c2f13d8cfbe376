// `slamtune schema`: the published schemas (docs/schema/) and reference pages (docs/usage/) are
// what the program prints, so editing a schema without regenerating them fails here; and every
// example file names its schema on its first line and passes it.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_fixture.hpp"

namespace slamtune::cli_test {
namespace {

const std::filesystem::path kSource = SLAMTUNE_SOURCE_DIR;

std::string printed(const std::string& arguments) {
  const auto out = shell(program("slamtune") + "schema " + arguments, kSource);
  EXPECT_EQ(out.exit_code, 0) << out.text;
  return out.text;
}

// The committed file must be what the program prints; the message says how to regenerate it.
void expect_committed(const std::string& arguments, const std::string& file) {
  EXPECT_EQ(read_file(kSource / file), printed(arguments))
      << file << " differs from `slamtune schema " << arguments
      << "`: regenerate it with  build/bin/slamtune schema " << arguments << " > " << file;
}

TEST(SchemaVerb, PublishedSchemasAndPagesAreWhatTheProgramPrints) {
  expect_committed("study", "docs/schema/study.schema.json");
  expect_committed("target", "docs/schema/target.schema.json");
  expect_committed("study --markdown", "docs/usage/study-file.md");
  expect_committed("target --markdown", "docs/usage/target-file.md");
}

TEST(SchemaVerb, TheSchemaIsDraft7JsonWithEveryStepAndAnInlineTarget) {
  const auto schema = nlohmann::json::parse(printed("study"));
  EXPECT_EQ(schema["$schema"], "http://json-schema.org/draft-07/schema#");
  for (const char* step :
       {"baseline", "sensitivity", "train", "select", "validate", "test", "ablation"})
    EXPECT_TRUE(schema["definitions"]["step"]["properties"].contains(step)) << step;
  for (const char* part : {"target", "space_entry", "optimizer"})
    EXPECT_TRUE(schema["definitions"].contains(part)) << part;
  // Every key of the file has a description.
  for (const auto& [key, sub] : schema["properties"].items())
    EXPECT_TRUE(sub.contains("description")) << key;
}

TEST(SchemaVerb, AnUnknownFileKindIsRefused) {
  const auto out = shell(program("slamtune") + "schema studdy", kSource);
  EXPECT_EQ(out.exit_code, 2) << out.text;
  EXPECT_TRUE(out.has("studdy")) << out.text;
}

TEST(SchemaVerb, EveryExampleNamesItsSchemaOnItsFirstLine) {
  for (const auto& entry : std::filesystem::directory_iterator(kSource / "examples")) {
    if (entry.path().extension() != ".yaml") continue;
    const auto text = read_file(entry.path());
    const auto first = text.substr(0, text.find('\n'));
    const std::string kind = entry.path().filename() == "stvo.yaml" ? "target" : "study";
    EXPECT_EQ(first, "# yaml-language-server: $schema=../docs/schema/" + kind + ".schema.json")
        << entry.path();
  }
}

}  // namespace
}  // namespace slamtune::cli_test
