#pragma once
// Helpers for trajectory tests: a scratch folder per test and the shared evo KITTI-00 data.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace slamtune::traj::testing {

inline std::filesystem::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::path(SLAMTUNE_BINARY_DIR) / "test-scratch" / "traj" /
             (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::filesystem::path write_file(const std::filesystem::path& path,
                                        const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

inline std::filesystem::path kitti00_dir() {
  return std::filesystem::path(SLAMTUNE_SHARED_DIR) / "testdata" / "evo-kitti00";
}

#define SLAMTUNE_REQUIRE_KITTI00()                                                              \
  do {                                                                                          \
    if (!std::filesystem::exists(::slamtune::traj::testing::kitti00_dir() / "KITTI_00_gt.txt")) \
      GTEST_SKIP() << "shared test data (evo-kitti00) not present";                             \
  } while (0)

}  // namespace slamtune::traj::testing
