#pragma once
// A fresh folder under the system temp directory, removed when the test ends.

#include <filesystem>
#include <random>
#include <string>

namespace slamtune::synth::testing {

class TempFolder {
 public:
  explicit TempFolder(const std::string& tag) {
    std::random_device device;
    path_ = std::filesystem::temp_directory_path() /
            ("slamtune-synth-" + tag + "-" + std::to_string(device()));
    std::filesystem::create_directories(path_);
  }
  ~TempFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace slamtune::synth::testing
