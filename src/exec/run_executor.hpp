#pragma once
// What runs a step's queued runs: the interface the pipeline drives (method/pipeline.hpp).
// The local parallel executor (exec/study_setup.hpp's ProcessRunExecutor), the worker pool
// and Slurm (exec/worker_pool_executor.hpp) implement it, and tests model a SLAM system with it.

#include <cstddef>
#include <cstdint>
#include <string>

#include "storage/storage.hpp"

namespace slamtune::exec {

class RunExecutor {
 public:
  virtual ~RunExecutor() = default;
  // Runs every queued run of the trials of `step` and returns when none is left. Returns false
  // when it was cancelled (Ctrl-C): the pipeline then stops where it is.
  virtual bool execute(storage::StudyId study, const std::string& step) = 0;
  // Returns once some run of the study finished since the last call returned (or none is left
  // queued or running), so that the caller can tell what finished and queue more while other
  // runs are still out: a run of a worker that died stays in doubt until the stale limit, and
  // the live workers must not wait for it. `queued_since` is how many runs the caller queued
  // since its last call. Returns false when cancelled. The default runs every queued run
  // (execute): an executor that runs them in its own process has none in doubt.
  virtual bool advance(storage::StudyId study, const std::string& step,
                       std::int64_t /*queued_since*/) {
    return execute(study, step);
  }
  // How many runs it can have going at once (all workers' slots), 0 when that is the study
  // file's `workers:`. A train step keeps at least this many trials queued, so that no slot
  // waits while another runs the only queued trial.
  virtual std::size_t slots(storage::StudyId /*study*/) { return 0; }
};

}  // namespace slamtune::exec
