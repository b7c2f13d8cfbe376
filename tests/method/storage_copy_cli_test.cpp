// `slamtune storage copy` on mistakes: a missing source is called a storage, not a study file,
// and a study that the source lacks leaves no new, empty SQLite file behind.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "storage/storage.hpp"

namespace {

const std::string kSlamtune = std::string(SLAMTUNE_BINARY_DIR) + "/bin/slamtune";

struct Output {
  int exit_code = -1;
  std::string text;
};

Output slamtune(const std::string& arguments) {
  Output out;
  FILE* pipe = popen((kSlamtune + " " + arguments + " 2>&1").c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buffer{};
  for (std::size_t n; (n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0;)
    out.text.append(buffer.data(), n);
  const int status = pclose(pipe);
  out.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

class StorageCopyCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kSlamtune)) GTEST_SKIP() << "no " << kSlamtune;
    dir = std::filesystem::path(SLAMTUNE_BINARY_DIR) / "test-scratch" / "method" /
          ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  std::filesystem::path dir;
};

TEST_F(StorageCopyCli, AMissingSourceIsCalledAStorage) {
  const auto out = slamtune("storage copy sqlite:" + (dir / "missing.db").string() +
                            " sqlite:" + (dir / "to.db").string());
  EXPECT_EQ(out.exit_code, 2) << out.text;
  EXPECT_NE(out.text.find("no such SQLite storage file"), std::string::npos) << out.text;
  EXPECT_EQ(out.text.find("study file"), std::string::npos) << out.text;
  EXPECT_FALSE(std::filesystem::exists(dir / "to.db"));
}

TEST_F(StorageCopyCli, AStudyTheSourceLacksLeavesNoEmptyDestination) {
  slamtune::storage::open_storage("sqlite:" + (dir / "from.db").string())->open_study("real");
  const auto out = slamtune("storage copy sqlite:" + (dir / "from.db").string() +
                            " sqlite:" + (dir / "to.db").string() + " --study nope");
  EXPECT_EQ(out.exit_code, 2) << out.text;
  EXPECT_NE(out.text.find("holds no study 'nope' (it has: real)"), std::string::npos) << out.text;
  EXPECT_FALSE(std::filesystem::exists(dir / "to.db")) << out.text;
}

}  // namespace
