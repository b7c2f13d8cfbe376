// A stand-in for slamtune's own `stvo`, honouring its command line exactly:
//   stvo --sequence DIR [--frames A:B] [--params F.yaml] [--set k=v]... [--seed N] [--threads N]
//        [--rectify-alpha A] --output TRAJ [--format kitti|tum] [--stats STATS.json]
//   stvo --print-params --json
// The stats say which --rectify-alpha it was given (0 when none), so that a test sees the
// rectification a study's ASL sequence asks for reach the program.
// Exit 0 ok, 2 bad parameters, 3 tracking lost. Its "tracking" copies DIR/poses.txt with noise.
#include <signal.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>

#include "fake_pose_io.hpp"

namespace {

const char* kListing = R"json({"parameters": [
 {"name": "noise", "type": "float", "default": 0.05, "min": 0.0, "max": 10.0,
  "description": "translation noise added to every pose (m)"},
 {"name": "lose_after", "type": "int", "default": 0, "min": 0, "max": 100000,
  "description": "lose tracking after this many frames (0: never)"},
 {"name": "work_ms", "type": "int", "default": 0, "min": 0, "max": 100000,
  "description": "CPU time to burn per run (ms)"},
 {"name": "crash", "type": "bool", "default": false, "description": "die with SIGSEGV"},
 {"name": "fail_frames", "type": "int", "default": 0, "min": 0, "max": 100000,
  "description": "frames reported as failed (pose predicted) in the stats"}]})json";

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> params{{"noise", "0.05"},
                                            {"lose_after", "0"},
                                            {"work_ms", "0"},
                                            {"crash", "false"},
                                            {"fail_frames", "0"}};
  std::string sequence, frames, output, format = "kitti", stats, params_file, alpha = "0";
  unsigned long seed = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "stvo: %s needs a value\n", arg.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--print-params") {
      std::printf("%s\n", kListing);
      return 0;
    }
    if (arg == "--json") continue;
    if (arg == "--sequence")
      sequence = next();
    else if (arg == "--frames")
      frames = next();
    else if (arg == "--params")
      params_file = next();
    else if (arg == "--seed")
      seed = std::stoul(next());
    else if (arg == "--threads")
      next();
    else if (arg == "--rectify-alpha")
      alpha = next();
    else if (arg == "--output")
      output = next();
    else if (arg == "--format")
      format = next();
    else if (arg == "--stats")
      stats = next();
    else if (arg == "--set") {
      const std::string kv = next();
      const auto eq = kv.find('=');
      params[kv.substr(0, eq)] = kv.substr(eq + 1);
    } else {
      std::fprintf(stderr, "stvo: unknown option %s\n", arg.c_str());
      return 2;
    }
  }
  if (!params_file.empty()) {
    std::ifstream in(params_file);
    if (!in) {
      std::fprintf(stderr, "stvo: cannot read %s\n", params_file.c_str());
      return 2;
    }
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      const auto colon = line.find(':');
      const std::string key = line.substr(0, colon);
      if (!params.count(key)) {
        std::fprintf(stderr, "stvo: unknown parameter '%s'\n", key.c_str());
        return 2;
      }
      params[key] = fake::yaml_value(params_file, key);
    }
  }
  if (sequence.empty() || output.empty() || format != "kitti") return 2;
  const auto truth = fake::read_kitti(sequence + "/poses.txt");
  std::size_t first = 0, end = truth.size();
  if (!frames.empty()) {
    const auto colon = frames.find(':');
    first = std::stoul(frames.substr(0, colon));
    if (colon + 1 < frames.size()) end = std::stoul(frames.substr(colon + 1));
  }
  if (params["crash"] == "true") raise(SIGSEGV);
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::milliseconds(std::atoi(params["work_ms"].c_str()));
  volatile double sink = 0;
  while (std::chrono::steady_clock::now() < until)
    for (int i = 0; i < 10000; ++i) sink = sink + std::sqrt(static_cast<double>(i));
  const std::size_t lose_after = std::stoul(params["lose_after"]);
  const std::size_t count = lose_after > 0 && lose_after < end - first ? lose_after : end - first;
  if (!fake::write_noisy(output, truth, first, count, std::atof(params["noise"].c_str()), seed))
    return 1;
  if (!stats.empty())
    std::ofstream(stats) << "{\"frames\": " << count << ", \"seed\": " << seed
                         << ", \"tracked_frames\": " << count - std::stoul(params["fail_frames"])
                         << ", \"rectify_alpha\": " << alpha << "}\n";
  return count < end - first ? 3 : 0;
}
