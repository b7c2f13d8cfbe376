// `slamtune synth`'s low-light options through the executable of this build: a sensor figure
// without --light, and values the model cannot use, stop with the house error format and exit
// 2 before anything is written; good values are recorded in synth.yaml. Skipped when the
// executable has not been built.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "temp_folder.hpp"

namespace slamtune::synth {
namespace {

using testing::TempFolder;

const std::string kSlamtune = std::string(SLAMTUNE_BINARY_DIR) + "/bin/slamtune";

struct Output {
  int exit_code = -1;
  std::string text;
};

Output synth(const std::filesystem::path& out, const std::string& arguments) {
  Output result;
  const std::string command = kSlamtune + " synth --out " + out.string() +
                              " --preset small --frames 1 --quiet " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    result.text.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

class LowLightCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kSlamtune)) GTEST_SKIP() << "no " << kSlamtune;
  }
};

void expect_refused(const std::string& arguments, const std::string& option) {
  TempFolder dir("ll-cli");
  const auto out = dir.path() / "sequence";
  const Output result = synth(out, arguments);
  EXPECT_EQ(result.exit_code, 2) << arguments << "\n" << result.text;
  EXPECT_EQ(result.text.rfind("slamtune: error: " + option + ":", 0), 0u) << arguments << "\n"
                                                                          << result.text;
  EXPECT_FALSE(std::filesystem::exists(out / "synth.yaml")) << arguments;
}

TEST_F(LowLightCli, SensorFiguresWithoutLightAreRefused) {
  for (const char* option : {"--electrons-per-level", "--read-noise", "--gain"}) {
    SCOPED_TRACE(option);
    expect_refused(std::string(option) + " 2", option);
  }
}

TEST_F(LowLightCli, UnusableValuesAreRefusedNamingTheOption) {
  expect_refused("--light 0", "--light");
  expect_refused("--light 1.2", "--light");
  expect_refused("--light 0.3 --read-noise -1", "--read-noise");
  expect_refused("--light 0.3 --electrons-per-level 0", "--electrons-per-level");
  expect_refused("--light 0.3 --gain -2", "--gain");
}

TEST_F(LowLightCli, GoodValuesAreRecordedInSynthYaml) {
  TempFolder dir("ll-cli-ok");
  const auto out = dir.path() / "sequence";
  const Output result =
      synth(out, "--light 0.5 --electrons-per-level 8 --read-noise 2.5 --gain 2 --noise 0");
  ASSERT_EQ(result.exit_code, 0) << result.text;
  std::ifstream in(out / "synth.yaml");
  std::ostringstream yaml;
  yaml << in.rdbuf();
  for (const char* line : {"  light: 0.5\n", "  electrons_per_level: 8\n",
                           "  read_noise_electrons: 2.5\n", "  gain: 2\n"})
    EXPECT_NE(yaml.str().find(line), std::string::npos) << line << yaml.str();
}

}  // namespace
}  // namespace slamtune::synth
