// The rates and spearman verbs end to end: the slamtune executable of this build on the
// thesis's own tables. Skipped when the executable has not been built.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace {

const std::string kSlamtune = std::string(SLAMTUNE_BINARY_DIR) + "/bin/slamtune";
const std::string kData = SLAMTUNE_METHOD_TEST_DATA;

struct Output {
  int exit_code = -1;
  std::string text;
};

Output run(const std::string& arguments) {
  Output out;
  const std::string command = kSlamtune + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.text.append(buffer.data(), n);
  const int status = pclose(pipe);
  out.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

class CliVerbs : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kSlamtune)) GTEST_SKIP() << "no " << kSlamtune;
  }
};

TEST_F(CliVerbs, SpearmanJsonGivesTheThesisRho) {
  const auto out = run("spearman --json " + kData + "/thesis_table32.csv");
  ASSERT_EQ(out.exit_code, 0) << out.text;
  const auto j = nlohmann::json::parse(out.text);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_NEAR(j[0]["rho"].get<double>(), 0.2181818, 1e-7);
  EXPECT_EQ(j[0]["significant"].get<bool>(), false);
  EXPECT_EQ(j[0]["p_method"].get<std::string>(), "t");
}

TEST_F(CliVerbs, RatesJsonGivesTheThesisGenerations) {
  const auto out = run("rates --json --default " + kData + "/thesis_default_ci.csv --candidates " +
                       kData + "/thesis_generations.csv");
  ASSERT_EQ(out.exit_code, 0) << out.text;
  const auto j = nlohmann::json::parse(out.text);
  const auto& configs = j["configs"];
  ASSERT_EQ(configs.size(), 3u);
  const double expected[3][4] = {{50, 20, 30, 0}, {50, 0, 50, 0}, {40, 0, 40, 20}};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(configs[i]["optimal"].get<double>(), expected[i][0]);
    EXPECT_DOUBLE_EQ(configs[i]["proximal"].get<double>(), expected[i][1]);
    EXPECT_DOUBLE_EQ(configs[i]["under_performing"].get<double>(), expected[i][2]);
    EXPECT_DOUBLE_EQ(configs[i]["failure"].get<double>(), expected[i][3]);
  }
  EXPECT_TRUE(configs[2]["sequences"][1]["error_reduction"].is_null());
}

TEST_F(CliVerbs, BadCsvExitsTwoNamingFileAndLine) {
  const auto out = run("rates --default " + kData + "/thesis_generations.csv --candidates " +
                       kData + "/thesis_generations.csv");
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_NE(out.text.find("thesis_generations.csv:2:"), std::string::npos) << out.text;
}

}  // namespace
