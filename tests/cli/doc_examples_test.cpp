// Every docs/usage page's example commands, run as a reader would run them: a code block that
// follows the line kMarker is run by /bin/sh -e, with this build's programs first on PATH, in a
// scratch folder of the page's own that links the repository's examples/ and tests/ (the pages
// name files there). Blocks of a page run in order in the same folder, so a later block uses
// what an earlier one made. A block fails the test when any of its commands fails. A page with
// no such block must say why here (kNotOffline): its commands need servers or a dataset.
//
// Under AddressSanitizer the programs of this build (stvo among them) reserve some 20 TB of
// address space for ASan's shadow memory at start, so a target's `memory_limit:` (RLIMIT_AS,
// e.g. examples/stvo.yaml's 4 GiB) makes every run abort before it begins. In such a build the
// pages see a copy of examples/ whose target files have their memory_limit line commented out,
// and the test says so in its output; the limit itself is tested with an uninstrumented child
// (tests/target/process_test.cpp, target_test.cpp), which the sanitized suite runs too.
#include <algorithm>
#include <iostream>
#include <map>
#include <sstream>
#include <vector>

#include "cli_fixture.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define SLAMTUNE_ADDRESS_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SLAMTUNE_ADDRESS_SANITIZED 1
#endif
#endif

namespace slamtune::cli_test {
namespace {

#ifdef SLAMTUNE_ADDRESS_SANITIZED
constexpr bool kAddressSanitized = true;
#else
constexpr bool kAddressSanitized = false;
#endif

const std::string kMarker = "<!-- example: runs offline (tests/cli/doc_examples_test.cpp) -->";
const std::filesystem::path kSource = SLAMTUNE_SOURCE_DIR;

// Pages whose examples cannot run here, and where their commands are tested instead.
const std::map<std::string, std::string> kNotOffline = {
    {"cluster.md", "PostgreSQL and Slurm: tests/method/cluster_test.cpp"},
    {"python.md",
     "Python, not shell: its walk-through runs in tests/python/test_docs_walkthrough.py"},
    {"study-file.md",
     "a reference page generated from the schema (tests/cli/schema_verb_test.cpp)"},
    {"target-file.md",
     "a reference page generated from the schema (tests/cli/schema_verb_test.cpp)"},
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

// examples/ as the pages see it under ASan: links to every entry, but a copy of each file that
// sets memory_limit, with that line commented out (see the top of this file). Returns the files
// changed.
std::vector<std::string> examples_without_memory_limits(const std::filesystem::path& to) {
  std::vector<std::string> changed;
  std::filesystem::create_directory(to);
  for (const auto& entry : std::filesystem::directory_iterator(kSource / "examples")) {
    const auto name = entry.path().filename();
    std::string text;
    if (entry.is_regular_file()) text = read_file(entry.path());
    std::istringstream in(text);
    std::string kept;
    bool limited = false;
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("memory_limit:", 0) == 0) {
        limited = true;
        line = "# (ASan build: RLIMIT_AS leaves no room for ASan's shadow memory) " + line;
      }
      kept += line + "\n";
    }
    if (limited) {
      write_file(to / name, kept);
      changed.push_back(name.string());
    } else {
      std::filesystem::create_symlink(entry.path(), to / name);
    }
  }
  return changed;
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
  std::filesystem::create_directory_symlink(kSource / "tests", dir / "tests");
  if (kAddressSanitized) {
    for (const auto& name : examples_without_memory_limits(dir / "examples"))
      std::cout << "[ NOTE     ] AddressSanitizer build: examples/" << name
                << " runs without its memory_limit (RLIMIT_AS leaves no room for ASan's shadow "
                   "memory)\n";
  } else {
    std::filesystem::create_directory_symlink(kSource / "examples", dir / "examples");
  }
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
                           // A test name is letters, digits and '_': study-file.md -> study_file.
                           auto name = page.param.substr(0, page.param.find('.'));
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace slamtune::cli_test
