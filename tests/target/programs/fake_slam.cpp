// A misbehaving SLAM stand-in for the target tests: one program, one behaviour per --mode.
//   good     write poses of --truth (frames --first .. --first+--frames) with --noise
//   short    as good, but only --tracked poses (lost tracking)
//   segv     die with SIGSEGV          hang     sleep forever (--ignore-term: ignore SIGTERM)
//   garbage  write text as trajectory  nan      write a pose with NaN
//   memory   allocate until it fails   silent   exit 0 without output
//   exit     exit with --code          spin     burn --cpu-ms of wall time (or --iterations
//                                               of fixed CPU work), then as good
//   noisy    print --bytes of output on stdout, then as good
// --args-out FILE writes every argv element NUL-terminated (shell-injection check).
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "fake_pose_io.hpp"

int main(int argc, char** argv) {
  std::map<std::string, std::string> opt;
  for (int i = 1; i + 1 < argc; i += 2) opt[argv[i]] = argv[i + 1];
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--ignore-term") signal(SIGTERM, SIG_IGN);
  auto get = [&](const std::string& key, const std::string& fallback = "") {
    const auto it = opt.find(key);
    return it == opt.end() ? fallback : it->second;
  };
  if (!get("--args-out").empty()) {
    std::ofstream out(get("--args-out"), std::ios::binary);
    for (int i = 0; i < argc; ++i) out << argv[i] << '\0';
  }
  const std::string mode = get("--mode", "good");
  const std::string output = get("--output", "trajectory.txt");
  const std::size_t first = std::stoul(get("--first", "0"));
  std::size_t frames = std::stoul(get("--frames", "10"));
  std::fprintf(stderr, "fake_slam: mode %s\n", mode.c_str());

  if (mode == "segv") {
    std::fprintf(stderr, "fake_slam: about to crash\n");
    std::fflush(stderr);
    raise(SIGSEGV);
  }
  if (mode == "hang") {
    while (true) pause();
  }
  if (mode == "silent") return 0;
  if (mode == "exit") return std::atoi(get("--code", "1").c_str());
  if (mode == "garbage") {
    std::ofstream(output) << "Tracking lost\nthis is not a trajectory 1 2 3\n";
    return 0;
  }
  if (mode == "nan") {
    std::ofstream(output) << "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 nan 0 1 0 0 0 0 1 0\n";
    return 0;
  }
  if (mode == "memory") {
    std::vector<char*> blocks;
    while (true) {
      char* block = new char[64 << 20];  // throws std::bad_alloc at the limit -> abort
      std::memset(block, 1, 64 << 20);
      blocks.push_back(block);
    }
  }
  if (mode == "spin" && !get("--iterations").empty()) {
    // A fixed amount of CPU work (not wall time), for throughput measurements.
    const long iterations = std::atol(get("--iterations").c_str());
    volatile double sink = 0;
    for (long k = 0; k < iterations; ++k)
      for (int i = 0; i < 10000; ++i) sink = sink + std::sqrt(static_cast<double>(i));
  } else if (mode == "spin") {
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::milliseconds(std::atoi(get("--cpu-ms", "100").c_str()));
    volatile double sink = 0;
    while (std::chrono::steady_clock::now() < until)
      for (int i = 0; i < 10000; ++i) sink = sink + std::sqrt(static_cast<double>(i));
  }
  if (mode == "noisy") {
    const long bytes = std::atol(get("--bytes", "1000000").c_str());
    std::string chunk(4096, 'x');
    chunk.back() = '\n';
    for (long written = 0; written < bytes; written += 4096)
      std::fwrite(chunk.data(), 1, 4096, stdout);
  }
  if (mode == "short") frames = std::stoul(get("--tracked", "1"));
  const auto truth = fake::read_kitti(get("--truth"));
  if (truth.empty()) {
    std::fprintf(stderr, "fake_slam: no ground truth at '%s'\n", get("--truth").c_str());
    return 4;
  }
  const double sigma = std::atof(get("--noise", "0.05").c_str());
  const unsigned long seed = std::stoul(get("--seed", "1"));
  return fake::write_noisy(output, truth, first, frames, sigma, seed) ? 0 : 5;
}
