#include "exec/worker_processes.hpp"

#include <algorithm>

namespace slamtune::exec {

std::vector<WorkerProcess> worker_processes(const std::vector<storage::WorkerRow>& rows) {
  std::vector<WorkerProcess> out;
  for (const auto& row : rows) {
    const auto same = std::find_if(out.begin(), out.end(), [&](const WorkerProcess& p) {
      return p.row.worker.host == row.worker.host && p.row.worker.pid == row.worker.pid &&
             p.row.worker.job_id == row.worker.job_id;
    });
    if (same == out.end()) {
      out.push_back({row, 1});
      continue;
    }
    auto& merged = same->row;
    ++same->registrations;
    merged.worker.id = std::min(merged.worker.id, row.worker.id);
    merged.worker.started_at = std::min(merged.worker.started_at, row.worker.started_at);
    merged.worker.heartbeat_at = std::max(merged.worker.heartbeat_at, row.worker.heartbeat_at);
    merged.running += row.running;
    merged.finished += row.finished;
    if (!merged.stopped_at || !row.stopped_at)
      merged.stopped_at.reset();  // one registration still working: the process is
    else
      merged.stopped_at = std::max(*merged.stopped_at, *row.stopped_at);
  }
  return out;
}

}  // namespace slamtune::exec
