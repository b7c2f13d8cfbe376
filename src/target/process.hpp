#pragma once
// Runs one program as a black box: fork + exec (never a shell, so no argument is ever
// re-parsed), in its own process group and working directory, stdout/stderr drained into
// size-capped files, a wall-clock timeout that sends SIGTERM and then SIGKILL to the whole
// group, an optional address-space limit, and the wall time, CPU time and peak RSS recorded.
// The child also gets PR_SET_PDEATHSIG, so a SLAM process never outlives a killed tuner.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace slamtune::target {

struct ProcessOptions {
  std::vector<std::string> argv;  // argv[0] is the program (a path; PATH is searched if bare)
  std::filesystem::path workdir;  // created if absent
  std::filesystem::path stdout_file;
  std::filesystem::path stderr_file;
  std::uintmax_t output_cap_bytes = 16u << 20;       // per stream; the rest is counted, not kept
  std::chrono::milliseconds timeout{0};              // 0: no limit
  std::chrono::milliseconds kill_grace{2000};        // SIGTERM -> SIGKILL delay
  std::optional<std::uintmax_t> memory_limit_bytes;  // RLIMIT_AS of the child
  std::vector<std::pair<std::string, std::string>> environment;  // added to the inherited one
  // Checked while waiting; when it becomes true the group is killed (Ctrl-C of the tuner).
  const std::atomic<bool>* cancel = nullptr;
};

enum class Termination {
  exited,           // normal exit, see exit_code
  signaled,         // killed by a signal it did not handle, see signal
  timed_out,        // killed by us at the timeout
  cancelled,        // killed by us because `cancel` was set
  failed_to_start,  // exec failed (no such program, not executable); see start_error
};

struct ProcessResult {
  Termination termination = Termination::failed_to_start;
  int exit_code = -1;  // when exited
  int signal = 0;      // when signaled (or the signal that ended a timed-out child)
  std::string start_error;
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;         // user + system of the child
  std::int64_t peak_rss_kb = 0;     // maximum resident set size of the child
  std::uintmax_t stdout_bytes = 0;  // total written by the child (may exceed the cap)
  std::uintmax_t stderr_bytes = 0;
};

// Runs the program to completion. Throws std::runtime_error only for failures of the tuner
// itself (cannot create the workdir or log files, fork fails); every way the child can fail is
// reported in the result.
ProcessResult run_process(const ProcessOptions& options);

// Name of a signal for humans ("SIGSEGV"), or "signal N".
std::string signal_name(int signal);

// The last `max_lines` lines of a text file (at most the last 64 kB are read).
std::string tail_lines(const std::filesystem::path& file, std::size_t max_lines);

}  // namespace slamtune::target
