// Keeping a rejection on a line the file has (core/input_lines.hpp): yaml-cpp marks an empty
// value at the end of a text one line past its last, and the readers name the last line then.
// Found by the fuzz harnesses (tests/fuzz/corpus/*/regression-*-at-end*).
#include "core/input_lines.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>

#include "core/search_space.hpp"

namespace slamtune {
namespace {

TEST(InputLines, LinesAreCountedAsAnEditorShowsThem) {
  EXPECT_EQ(editor_line_count(""), 1u);
  EXPECT_EQ(editor_line_count("a"), 1u);
  EXPECT_EQ(editor_line_count("a\n"), 1u);
  EXPECT_EQ(editor_line_count("a\nb"), 2u);
  EXPECT_EQ(editor_line_count("a\n\n"), 2u);
}

TEST(InputLines, ALinePastTheEndBecomesTheLastLineWithTheSameMessage) {
  const InputError past("f.yaml", 3, "end of sequence flow not found");
  const auto kept = within_lines(past, "f.yaml", "a: 1\nb: [2\n");
  EXPECT_EQ(kept.source(), "f.yaml");
  EXPECT_EQ(kept.line(), 2u);
  EXPECT_STREQ(kept.what(), "f.yaml:2: end of sequence flow not found");
}

TEST(InputLines, AnErrorOnALineTheTextHasOrAboutAnotherFileIsLeftAsItIs) {
  EXPECT_EQ(within_lines(InputError("f.yaml", 2, "x"), "f.yaml", "a\nb\n").line(), 2u);
  EXPECT_EQ(within_lines(InputError("f.yaml", 0, "x"), "f.yaml", "a\n").line(), 0u);
  EXPECT_EQ(within_lines(InputError("other.yaml", 9, "x"), "f.yaml", "a\n").line(), 9u);
}

TEST(InputLines, ASpaceBoundLeftEmptyAtTheEndOfTheFileIsNamedOnALineOfIt) {
  // As a study's setup reads `space:` (method/study_setup.cpp): the node, then the file's text.
  const auto file = std::filesystem::temp_directory_path() /
                    ("slamtune-input-lines-" + std::to_string(::getpid()) + ".yaml");
  const std::string text = "space:\n  a:\n    type: int\n    min:\n";  // yaml-cpp: line 5
  std::ofstream(file) << text;
  try {
    search_space_from_yaml(YAML::Load(text)["space"], file.string());
    ADD_FAILURE() << "an empty bound was accepted";
  } catch (const InputError& e) {
    const auto kept = within_lines_of_its_file(e);
    EXPECT_GE(kept.line(), 1u) << kept.what();
    EXPECT_LE(kept.line(), editor_line_count(text)) << kept.what();
  }
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace slamtune
