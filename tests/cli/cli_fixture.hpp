#pragma once
// Runs the programs of this build as a user would, in a scratch folder of the test's own, and
// gives back their exit code and output (stdout and stderr together).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace slamtune::cli_test {

// The programs of this build, or of SLAMTUNE_CLI_TEST_BIN (another build's bin/, e.g. to see
// these tests fail on the programs from before a fix).
inline const std::filesystem::path kBin = std::getenv("SLAMTUNE_CLI_TEST_BIN")
                                              ? std::getenv("SLAMTUNE_CLI_TEST_BIN")
                                              : std::filesystem::path(SLAMTUNE_BINARY_DIR) / "bin";

struct Output {
  int exit_code = -1;
  std::string text;
  bool has(const std::string& needle) const { return text.find(needle) != std::string::npos; }
};

// `command` through /bin/sh in `cwd`, stderr joined to stdout.
inline Output shell(const std::string& command, const std::filesystem::path& cwd) {
  Output out;
  const std::string line = "cd '" + cwd.string() + "' && " + command + " 2>&1";
  FILE* pipe = popen(line.c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.text.append(buffer.data(), n);
  const int status = pclose(pipe);
  out.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

// `program` of this build, quoted for the shell. (Built with +=: GCC 12 warns, wrongly, on
// "literal" + std::string&& under -O3, -Wrestrict.)
inline std::string program(const std::string& name) {
  std::string quoted = "'";
  quoted += (kBin / name).string();
  quoted += "' ";
  return quoted;
}

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void write_file(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

// A fresh scratch folder per test, with `slamtune` as the program name.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* program : {"slamtune", "slamtune-full", "fake_slam"})
      if (!std::filesystem::exists(kBin / program)) GTEST_SKIP() << "no " << (kBin / program);
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = std::filesystem::path(SLAMTUNE_BINARY_DIR) / "test-scratch" / "cli" /
          (std::string(info->test_suite_name()) + "." + info->name());
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  Output slamtune(const std::string& arguments) const {
    return shell(program("slamtune") + arguments, dir);
  }
  // A small synthetic sequence with ground truth (10 frames), made once per test.
  std::filesystem::path sequence(const std::string& name = "seq", int seed = 1) const {
    const auto out = slamtune("synth --preset small --frames 10 --quiet --seed " +
                              std::to_string(seed) + " --out " + name);
    EXPECT_EQ(out.exit_code, 0) << out.text;
    return dir / name;
  }
  // Five validation sequences val-1 .. val-5 (a race needs 5 at alpha 0.05 for one candidate:
  // the sequence is its unit of evidence); returns their study-file entries "v1: val-1, ...".
  std::string validation_sequences() const {
    std::string entries;
    for (int i = 1; i <= 5; ++i) {
      const std::string name = "val-" + std::to_string(i);
      sequence(name, 100 + i);
      entries += i > 1 ? ", v" : "v";
      entries += std::to_string(i);
      entries += ": ";
      entries += name;
    }
    return entries;
  }
  // A command target running fake_slam in `mode` (good: every frame tracked with small noise).
  std::string fake_target(const std::string& executable, const std::string& mode = "good") const {
    return "kind: command\nexecutable: " + executable +
           "\ncommand: [\"{executable}\", --truth, \"{sequence}/poses.txt\", --first, "
           "\"{first_frame}\", --frames, \"10\", --output, \"{output}\", --seed, \"{seed}\", "
           "--mode, " +
           mode +
           ", --noise, \"{param:noise}\"]\ntimeout: 20s\nparameters:\n"
           "  - {name: noise, type: float, default: 0.1, min: 0, max: 1.0}\n";
  }
  std::filesystem::path dir;
};

}  // namespace slamtune::cli_test
