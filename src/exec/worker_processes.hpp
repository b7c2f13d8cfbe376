#pragma once
// Who worked on a study, one row per process. A local `study run` registers a worker for each
// batch of runs it drains (a study of 26 batches has 26 registrations with the driver's pid),
// and a `slamtune worker` registers once; shown per registration, one local run looked like 26
// stopped workers. `study status` and the dashboard show processes instead.

#include <cstddef>
#include <vector>

#include "storage/storage.hpp"

namespace slamtune::exec {

struct WorkerProcess {
  storage::WorkerRow row;  // the merged row: runs summed, first start, last heartbeat
  std::size_t registrations = 1;
};

// Rows of one process (same host, pid and batch job) merged, in the order the rows came: a
// process is working while any of its registrations is, else stopped at the last one's stop.
std::vector<WorkerProcess> worker_processes(const std::vector<storage::WorkerRow>& rows);

}  // namespace slamtune::exec
