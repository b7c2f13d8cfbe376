#pragma once
// Is the worker that holds a run still alive? On the same host a pid plus its start time (so a
// recycled pid is not mistaken for the old process) answers at once; across hosts only the
// heartbeat can.

#include <cstdint>
#include <string>

namespace slamtune::storage {

std::string this_host_name();
// The batch job this process runs in: "JOB_TASK" for a Slurm array task, the job id for a
// plain Slurm job, "" outside a batch system.
std::string this_batch_job_id();
// Start time of a process in clock ticks since boot (/proc/PID/stat field 22), "" if unknown.
std::string process_start_token(std::int64_t pid);
// True when a process with this pid exists and (if `start_token` is not empty) started then.
bool process_alive(std::int64_t pid, const std::string& start_token);

// A worker that holds running runs, as a storage backend reads it.
struct RunHolder {
  std::string host;
  std::int64_t pid = 0;
  std::string process_start;
  bool silent = false;   // no heartbeat for longer than the stale limit
  bool stopped = false;  // unregistered (it ended, or its batch job did)
};
// The rule every backend re-queues by: the holder stopped, fell silent, or runs on this host
// and its process is gone (its runs go back to the queue at once, without waiting for silence).
bool holder_is_dead(const RunHolder& holder, const std::string& this_host);

}  // namespace slamtune::storage
