#pragma once
// `study run --executor workers|slurm`: the driver asks and tells, other processes run. The
// pipeline queues a step's runs as always; this executor only waits until workers (started by
// hand, or submitted to Slurm by it) have finished them. While it waits it re-queues the runs of
// workers that died: silent past the stale limit, gone from this host, or (with Slurm) whose
// array task left the queue (scancel, node failure, preemption, time limit). With Slurm it keeps
// the array at the asked number of workers, resubmitting when tasks end while runs remain, and
// cancels its jobs at the end or on Ctrl-C.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "exec/run_executor.hpp"
#include "exec/slurm_array.hpp"
#include "storage/storage.hpp"

namespace slamtune::exec {

struct WorkerPoolOptions {
  // The wait between looks at storage: short while runs are finishing, doubling up to
  // `poll_max` while nothing changes (the driver of an idle study costs the server nothing).
  std::chrono::milliseconds poll_min{5};
  std::chrono::milliseconds poll_max{500};
  std::chrono::seconds stale_after{60};
  std::chrono::seconds status_every{10};  // a progress line this often (the first after it)
  bool quiet = false;                     // no progress lines (study run --quiet)
  std::string study_name;                 // for the hint of how to start workers
  // Slurm only (none: external workers started by the user).
  std::optional<exec::SlurmArrayOptions> slurm;
  // Slurm: array tasks kept alive while runs remain. Both: with `jobs_per_worker`, the run
  // slots the driver keeps queued for (a train step asks that many trials at once).
  int workers = 2;
  int jobs_per_worker = 1;
  std::vector<std::string> command;  // the worker's argv (slamtune worker --storage ...)
  int max_resubmits = 0;             // 0: 10 x workers tasks in all, then fail
};

class WorkerPoolExecutor : public RunExecutor {
 public:
  WorkerPoolExecutor(storage::Storage& storage, WorkerPoolOptions options, std::ostream& log);
  ~WorkerPoolExecutor() override;
  bool execute(storage::StudyId study, const std::string& step) override;
  // Waits only until the study's unfinished runs are fewer than when it last returned (plus
  // those queued since): one finished run, not the whole queue.
  bool advance(storage::StudyId study, const std::string& step, std::int64_t queued_since) override;
  // The asked slots, or those of the workers registered and working now if they are more.
  std::size_t slots(storage::StudyId study) override;

 private:
  void keep_slurm_workers(storage::StudyId study, std::int64_t queued);
  // Polls storage (re-queuing dead workers' runs, keeping Slurm tasks, logging progress) until
  // `enough(unfinished runs)` or none is left; false when cancelled.
  bool wait(storage::StudyId study, const std::string& step,
            const std::function<bool(std::int64_t)>& enough);

  storage::Storage& storage_;
  WorkerPoolOptions options_;
  std::ostream& log_;
  std::unique_ptr<exec::SlurmArray> slurm_;
  bool told_how_to_start_ = false;
  // Kept across steps and batches: each train batch is an execute() of its own, and a line at
  // the start of each said "0 running" before the workers had had a moment to claim.
  std::optional<std::chrono::steady_clock::time_point> next_status_;
  // The study's unfinished runs when wait() last returned: advance() waits for fewer.
  std::optional<std::int64_t> last_unfinished_;
};

}  // namespace slamtune::exec
