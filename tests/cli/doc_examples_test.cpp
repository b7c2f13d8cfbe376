// Every docs/usage page's example commands, run as a reader would run them: a code block that
// follows the line kMarker is run by /bin/sh -e, with this build's programs first on PATH, in a
// scratch folder of the page's own that links the repository's examples/ and tests/ (the pages
// name files there). Blocks of a page run in order in the same folder, so a later block uses
// what an earlier one made. A block fails the test when any of its commands fails. A page with
// no such block must say why here (kNotOffline): its commands need servers or a dataset.
#include <algorithm>
#include <map>
#include <vector>

#include "cli_fixture.hpp"

namespace slamtune::cli_test {
namespace {

const std::string kMarker = "<!-- example: runs offline (tests/cli/doc_examples_test.cpp) -->";
const std::filesystem::path kSource = SLAMTUNE_SOURCE_DIR;

// Pages whose examples cannot run here, and where their commands are tested instead.
const std::map<std::string, std::string> kNotOffline = {
    {"cluster.md", "PostgreSQL and Slurm: tests/method/cluster_test.cpp"},
    {"serve.md", "a server that runs until stopped: tests/serve, tests/cli/serve_port_test.cpp"},
    {"optim.md",
     "study-file syntax only: method.md's example study runs an optimiser, tests/optim "
     "every kind"},
};

struct Block {
  std::size_t line = 0;  // of the opening fence
  std::string text;
};

std::vector<Block> marked_blocks(const std::filesystem::path& page) {
  std::vector<Block> blocks;
  std::istringstream in(read_file(page));
  bool marked = false, inside = false;
  std::size_t number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (inside) {
      if (line.rfind("```", 0) == 0)
        inside = false;
      else
        blocks.back().text += line + "\n";
      continue;
    }
    if (marked && line.rfind("```", 0) == 0) {
      blocks.push_back({number, ""});
      inside = true;
    }
    marked = line == kMarker;
  }
  return blocks;
}

std::vector<std::string> usage_pages() {
  std::vector<std::string> pages;
  for (const auto& entry : std::filesystem::directory_iterator(kSource / "docs" / "usage"))
    if (entry.path().extension() == ".md") pages.push_back(entry.path().filename().string());
  std::sort(pages.begin(), pages.end());
  return pages;
}

class DocExamples : public CliTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(DocExamples, EveryMarkedExampleRunsOffline) {
  const std::string page = GetParam();
  const auto blocks = marked_blocks(kSource / "docs" / "usage" / page);
  if (blocks.empty()) {
    ASSERT_TRUE(kNotOffline.contains(page))
        << page << " has no example marked " << kMarker
        << ": mark the ones that run offline, or say in kNotOffline why none can";
    GTEST_SKIP() << page << ": " << kNotOffline.at(page);
  }
  for (const char* shared : {"examples", "tests"})
    std::filesystem::create_directory_symlink(kSource / shared, dir / shared);
  for (const auto& block : blocks) {
    write_file(dir / "block.sh", "set -e\n" + block.text);
    const auto out =
        shell(std::string("PATH='") + kBin.string() + "':\"$PATH\" /bin/sh block.sh", dir);
    EXPECT_EQ(out.exit_code, 0) << "docs/usage/" << page << ":" << block.line << ":\n"
                                << block.text << "--- output:\n"
                                << out.text;
  }
}

INSTANTIATE_TEST_SUITE_P(UsagePages, DocExamples, ::testing::ValuesIn(usage_pages()),
                         [](const ::testing::TestParamInfo<std::string>& page) {
                           return page.param.substr(0, page.param.find('.'));
                         });

}  // namespace
}  // namespace slamtune::cli_test
