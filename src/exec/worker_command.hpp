#pragma once
// `slamtune worker`: a process that claims queued runs of a study, runs them, stores results
// and heartbeats, and exits when idle. It learns everything else from storage: the study's
// record names its study file (read with --path-map applied), which gives the target, the
// sequences and the scoring. Any number of workers, on any machines that see the files, share a
// study safely: a claim is atomic, and a dead worker's runs are re-queued by the driver.

#include <chrono>
#include <cstddef>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace slamtune::exec {

struct WorkerOptions {
  std::string storage;                // storage URL (required)
  std::optional<std::string> study;   // none: any study of the storage with queued runs
  std::size_t jobs = 1;               // runs at once in this worker
  double idle_exit_seconds = 60.0;    // exit after this long without a run to do
  std::vector<std::string> path_map;  // FROM=TO
  std::string work_root;              // default: the driver's (<study file dir>/<study>-runs)
  bool quiet = false;
};

// Returns the exit code: 0 when it went idle (or ran out of work), 1 when interrupted.
int run_worker(const WorkerOptions& options, std::ostream& log);

}  // namespace slamtune::exec
