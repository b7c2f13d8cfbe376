#pragma once
// What runs a step's queued runs: the interface the pipeline drives (method/pipeline.hpp).
// The local parallel executor (exec/study_setup.hpp's ProcessRunExecutor), the worker pool
// and Slurm (exec/worker_pool_executor.hpp) implement it, and tests model a SLAM system with it.

#include <cstddef>
#include <string>

#include "storage/storage.hpp"

namespace slamtune::exec {

class RunExecutor {
 public:
  virtual ~RunExecutor() = default;
  // Runs every queued run of the trials of `step` and returns when none is left. Returns false
  // when it was cancelled (Ctrl-C): the pipeline then stops where it is.
  virtual bool execute(storage::StudyId study, const std::string& step) = 0;
  // How many runs it can have going at once (all workers' slots), 0 when that is the study
  // file's `workers:`. A train step asks at least this many trials at once, so that no slot
  // waits while another runs the only queued trial.
  virtual std::size_t slots(storage::StudyId /*study*/) { return 0; }
};

}  // namespace slamtune::exec
