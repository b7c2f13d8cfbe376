#include "storage/process_liveness.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace slamtune::storage {

std::string this_host_name() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

std::string this_batch_job_id() {
  const auto get = [](const char* name) -> std::string {
    const char* value = std::getenv(name);
    return value ? value : "";
  };
  const std::string array_job = get("SLURM_ARRAY_JOB_ID");
  const std::string array_task = get("SLURM_ARRAY_TASK_ID");
  if (!array_job.empty() && !array_task.empty()) return array_job + "_" + array_task;
  return get("SLURM_JOB_ID");
}

namespace {

struct ProcStat {
  char state = '?';
  std::string start_token;
};

bool read_proc_stat(std::int64_t pid, ProcStat& stat) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!std::getline(in, text)) return false;
  // Field 2 (the command) is in parentheses and may hold spaces: count from the last ')'.
  const auto close = text.rfind(')');
  if (close == std::string::npos) return false;
  std::istringstream fields(text.substr(close + 1));
  std::string field;
  for (int index = 3; index <= 22 && (fields >> field); ++index) {
    if (index == 3 && !field.empty()) stat.state = field[0];
    if (index == 22) stat.start_token = field;
  }
  return true;
}

}  // namespace

std::string process_start_token(std::int64_t pid) {
  ProcStat stat;
  return read_proc_stat(pid, stat) ? stat.start_token : std::string();
}

bool process_alive(std::int64_t pid, const std::string& start_token) {
  if (pid <= 0) return false;
  if (kill(static_cast<pid_t>(pid), 0) != 0 && errno != EPERM) return false;
  ProcStat stat;
  if (!read_proc_stat(pid, stat)) return true;  // no /proc: trust kill(), the heartbeat decides
  if (stat.state == 'Z' || stat.state == 'X') return false;  // dead, waiting to be reaped
  return start_token.empty() || stat.start_token == start_token;
}

bool holder_is_dead(const RunHolder& holder, const std::string& this_host) {
  return holder.stopped || holder.silent ||
         (holder.host == this_host && !process_alive(holder.pid, holder.process_start));
}

}  // namespace slamtune::storage
