// The quick-try block of docs/usage/cluster.md, run as the page writes it: its own PostgreSQL,
// stvo on synthetic streets, two Slurm workers, `study status`. Two lines differ, for a test
// inside a built tree: the install and build lines are left out (this test is built already),
// and the Slurm cluster is the one the cluster tests keep up (two one-node clusters cannot
// share this machine's Slurm ports), which the block therefore does not stop.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../storage/postgres_server.hpp"

namespace {

using slamtune::testing::run_command;

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// The first fenced block after the heading.
std::string block_after(const std::string& page, const std::string& heading) {
  const auto at = page.find(heading);
  if (at == std::string::npos) return "";
  const auto open = page.find("```\n", at);
  const auto close = page.find("```\n", open + 4);
  if (open == std::string::npos || close == std::string::npos) return "";
  return page.substr(open + 4, close - open - 4);
}

TEST(QuickTry, TheBlockOfClusterMdRuns) {
  const std::filesystem::path source = SLAMTUNE_SOURCE_DIR;
  const std::filesystem::path build = SLAMTUNE_BINARY_DIR;
  if (!std::filesystem::exists(build / "bin" / "stvo")) GTEST_SKIP() << "no stvo built";
  std::ifstream in(source / "docs" / "usage" / "cluster.md");
  std::stringstream page;
  page << in.rdbuf();
  const std::string block =
      block_after(page.str(), "## A one-machine Slurm and PostgreSQL for trying it out");
  ASSERT_NE(block.find("slamtune study run"), std::string::npos) << block;

  const auto scratch = build / "test-scratch" / "method" / "QuickTry";
  std::filesystem::remove_all(scratch);
  std::filesystem::create_directories(scratch);
  std::filesystem::permissions(scratch, std::filesystem::perms::all);  // the server's user
  const std::string slurm_state = (build / "test-slurm").string();
  std::string script = "set -euo pipefail\ncd '" + source.string() + "'\n";
  std::istringstream lines(block);
  for (std::string line; std::getline(lines, line);) {
    if (line.starts_with("bash scripts/install-deps.sh") ||
        line.starts_with("bash scripts/build.sh"))
      continue;
    line = replace_all(line, "$PWD/build/bin", (build / "bin").string());
    line = replace_all(line, "try=/tmp/slamtune-try", "try=" + scratch.string());
    line = replace_all(line, "up $try/slurm", "up " + slurm_state);
    line = replace_all(line, "bash scripts/slurm-single-node.sh down $try/slurm; ", "");
    script += line + "\n";
  }
  std::ofstream(scratch / "block.sh") << script;
  int status = 0;
  const std::string out = run_command("bash '" + (scratch / "block.sh").string() + "'", &status);
  // The block's own server is stopped, whatever happened.
  run_command("bash '" + (source / "scripts" / "postgres-private.sh").string() + "' down '" +
              (scratch / "pg").string() + "'");
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << script << "\n" << out;
  EXPECT_NE(out.find("slurm: submitted job"), std::string::npos) << out;
  EXPECT_NE(out.find("test-full"), std::string::npos) << out;
  EXPECT_NE(out.find("workers ("), std::string::npos) << out;  // study status lists them
}

}  // namespace
