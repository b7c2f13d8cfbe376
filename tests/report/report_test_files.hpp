#pragma once
// Files for the report tests: a whole file's bytes, and a scratch folder of the running test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace slamtune::report::testing {

inline std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// One folder per test and process (ctest runs a fixture's tests in parallel), emptied.
inline std::filesystem::path per_test_dir(const std::string& prefix) {
  const auto dir = std::filesystem::temp_directory_path() /
                   (prefix + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() +
                    "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

}  // namespace slamtune::report::testing
