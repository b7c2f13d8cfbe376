#pragma once
// Shared by the run_* benchmarks: a scratch folder, a tiny sequence with ground truth, and the
// fake_slam stand-in target (built with the tests: cmake --build B --target fake_slam).
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "target/target.hpp"

namespace slamtune::bench {

inline std::filesystem::path fake_slam() {
  const auto path = std::filesystem::path(SLAMTUNE_BINARY_DIR) / "bin" / "fake_slam";
  if (!std::filesystem::exists(path)) {
    std::fprintf(stderr, "build fake_slam first: cmake --build %s --target fake_slam\n",
                 SLAMTUNE_BINARY_DIR);
    std::exit(2);
  }
  return path;
}

inline std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("slamtune-bench-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

inline target::SequenceRef tiny_sequence(const std::filesystem::path& dir, std::size_t frames) {
  std::filesystem::create_directories(dir / "seq");
  std::ofstream poses(dir / "seq" / "poses.txt");
  for (std::size_t i = 0; i < frames; ++i) {
    const double a = 0.05 * static_cast<double>(i);
    poses << std::cos(a) << " 0 " << std::sin(a) << " " << 20 * std::sin(a) << " 0 1 0 0 "
          << -std::sin(a) << " 0 " << std::cos(a) << " " << 20 * (1 - std::cos(a)) << "\n";
  }
  target::SequenceRef ref;
  ref.name = "seq";
  ref.path = dir / "seq";
  ref.total_frames = ref.end_frame = frames;
  ref.ground_truth = dir / "seq" / "poses.txt";
  return ref;
}

// fake_slam as a command target: `extra` arguments select its behaviour.
inline target::TargetSpec fake_target(const target::SequenceRef& sequence,
                                      std::vector<std::string> extra, std::size_t frames) {
  target::TargetSpec spec;
  spec.kind = target::TargetKind::command;
  spec.executable = fake_slam().string();
  spec.command = {"{executable}",
                  "--truth",
                  sequence.ground_truth->string(),
                  "--frames",
                  std::to_string(frames),
                  "--output",
                  "{output}",
                  "--seed",
                  "{seed}"};
  spec.command.insert(spec.command.end(), extra.begin(), extra.end());
  spec.timeout = std::chrono::seconds(60);
  return spec;
}

}  // namespace slamtune::bench
