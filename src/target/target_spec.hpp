#pragma once
// A target description (a YAML file): which SLAM system, how to run it, how long it may take,
// how much memory it may use, where its trajectory appears and which parameters it has.
//
//   kind: command                       # stvo | command | orbslam2
//   executable: bin/my_slam             # with a '/': relative to this file; bare: on PATH
//   command: ["{executable}", "--settings", "{config}", "--seq", "{sequence}",
//             "--out", "{output}", "--seed", "{seed}", "--ratio", "{param:matcher.ratio}"]
//   settings: {template: my_slam.yaml, format: yaml, file: settings.yaml}
//   output: {file: trajectory.txt, format: kitti}   # kitti | tum
//   timeout: 120s                       # wall clock; then SIGTERM, and SIGKILL after kill_grace
//   kill_grace: 2s
//   memory_limit: 4GiB                  # address-space limit of the process
//   min_tracked_fraction: 0.9           # fewer tracked frames: outcome incomplete
//   parameters: [{name: matcher.ratio, type: float, default: 0.8, min: 0.5, max: 1.0}]
//   # or: parameters_file: params.json | parameters_from: ["--print-params", "--json"]

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/config.hpp"
#include "core/parameter_listing.hpp"
#include "target/settings_writer.hpp"
#include "traj/trajectory_io.hpp"

namespace slamtune::target {

enum class TargetKind { stvo, command, orbslam2 };
std::string_view to_string(TargetKind kind);

struct TargetSpec {
  TargetKind kind = TargetKind::command;
  std::filesystem::path source;      // the YAML file (or "" when built in code)
  std::string executable;            // path or bare name (PATH); stvo: beside slamtune
  std::size_t executable_line = 0;   // its line in the target file (0: not given there)
  std::vector<std::string> command;  // argv template; empty: the kind's preset
  // Settings file written per run: patched from a template, or written fresh.
  std::optional<std::filesystem::path> settings_template;
  SettingsFormat settings_format = SettingsFormat::yaml;
  std::string settings_file = "settings.yaml";  // name inside the run's workdir
  bool add_missing_keys = false;
  std::string output_file = "trajectory.txt";  // inside the workdir
  traj::TrajectoryFormat output_format = traj::TrajectoryFormat::kitti;
  std::optional<std::filesystem::path> vocabulary;  // orbslam2
  std::chrono::milliseconds timeout{0};
  std::chrono::milliseconds kill_grace{2000};
  std::optional<std::uintmax_t> memory_limit_bytes;
  std::uintmax_t output_cap_bytes = 16u << 20;
  double min_tracked_fraction = 0.9;
  std::size_t stderr_tail_lines = 20;
  std::vector<std::pair<std::string, std::string>> environment;
  std::optional<ParameterListing> parameters;  // what the target can be tuned on
  // Exit codes with a meaning of their own (stvo: 3 = tracking lost -> incomplete).
  std::vector<int> lost_exit_codes;
};

// Reads and checks a target file; InputError naming file and line for anything wrong. A
// `parameters_from` listing is imported by running the executable once.
TargetSpec load_target_spec(const std::filesystem::path& file);
// The same from already-parsed YAML text (`source` names it in errors; relative paths resolve
// against `base_dir`).
TargetSpec parse_target_spec(const std::string& yaml_text, const std::string& source,
                             const std::filesystem::path& base_dir);

// The argv template a kind uses when `command` is empty.
std::vector<std::string> preset_command(TargetKind kind);

// Runs `executable args...` (e.g. --print-params --json) and parses its listing.
ParameterListing import_parameter_listing(const std::string& executable,
                                          const std::vector<std::string>& args,
                                          const std::string& source);

// "120s", "500ms", "2m", "1h" or a bare number of seconds.
std::chrono::milliseconds parse_duration(std::string_view text, const std::string& source,
                                         std::size_t line);
// "4GiB", "512MiB", "512MB", "1G", "1000000" (bytes).
std::uintmax_t parse_byte_size(std::string_view text, const std::string& source, std::size_t line);

// The stvo program next to the running executable, else "stvo" (found on PATH).
std::string default_stvo_executable();

}  // namespace slamtune::target
