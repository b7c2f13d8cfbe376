#include "exec/executor.hpp"

#include <signal.h>
#include <unistd.h>

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "exec/progress.hpp"

namespace slamtune::exec {
namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void on_interrupt(int) {
  g_interrupted.store(true);
  // A second Ctrl-C ends slamtune at once; children follow through PR_SET_PDEATHSIG.
  ::signal(SIGINT, SIG_DFL);
  ::signal(SIGTERM, SIG_DFL);
}

// Trials are read once per drain, not once per run (a trial has many repeats).
class TrialCache {
 public:
  explicit TrialCache(storage::Storage& storage) : storage_(storage) {}
  storage::TrialRecord get(storage::TrialId id) {
    {
      std::lock_guard lock(mutex_);
      if (const auto it = trials_.find(id); it != trials_.end()) return it->second;
    }
    storage::TrialRecord record = storage_.trial(id);
    std::lock_guard lock(mutex_);
    return trials_.emplace(id, std::move(record)).first->second;
  }

 private:
  storage::Storage& storage_;
  std::mutex mutex_;
  std::map<storage::TrialId, storage::TrialRecord> trials_;
};

// What the threads of one drain share: the report, the first error, and the flags that stop
// them. Every error stops the drain (abort) and the first is rethrown after the threads end.
struct DrainShared {
  ExecutorReport report;
  std::mutex report_mutex;
  std::exception_ptr first_error;
  std::atomic<bool> abort{false};  // stops our own children when a run throws
  // run_process polls one flag: the watcher folds the user's cancel and `abort` into `stop`.
  std::atomic<bool> stop{false};

  void keep_error() {
    std::lock_guard lock(report_mutex);
    if (!first_error) first_error = std::current_exception();
    abort = true;
  }
  // Counts a run's end by how storage took it.
  void count(bool stored, const storage::RunResultRecord& record) {
    std::lock_guard lock(report_mutex);
    if (!stored)
      ++report.refused;
    else if (record.outcome == target::Outcome::interrupted)
      ++report.interrupted;
    else {
      ++report.finished;
      if (target::is_failure(record.outcome)) ++report.failed;
    }
  }
};

// For idle_exit: the last time any thread claimed or finished a run, and how many are busy.
class Activity {
 public:
  explicit Activity(std::chrono::steady_clock::time_point start)
      : last_(start.time_since_epoch().count()) {}
  void touch() { last_ = std::chrono::steady_clock::now().time_since_epoch().count(); }
  std::chrono::steady_clock::duration idle_for() const {
    const auto since =
        std::chrono::steady_clock::time_point(std::chrono::steady_clock::duration(last_.load()));
    return std::chrono::steady_clock::now() - since;
  }
  std::atomic<std::int64_t> busy{0};

 private:
  std::atomic<std::chrono::steady_clock::rep> last_;
};

// Threads looking for a run at the same moment share one claim: the first claims as many runs
// as there are threads looking (one round trip to storage), the others take theirs from
// `ready_`. Every claimed run is taken by one of the threads that were looking (each of them
// pops one once it holds the lock), so `ready_` is empty when the threads end.
class SharedClaim {
 public:
  SharedClaim(storage::Storage& storage, storage::StudyId study, storage::WorkerId worker,
              const std::optional<std::string>& step)
      : storage_(storage), study_(study), worker_(worker), step_(step) {}

  std::optional<storage::RunRecord> next() {
    ++looking_;
    std::lock_guard lock(mutex_);
    try {
      if (ready_.empty()) {
        for (auto& run :
             storage_.claim_runs(study_, worker_, std::max<std::size_t>(looking_, 1), step_))
          ready_.push_back(std::move(run));
      }
    } catch (...) {
      --looking_;
      throw;
    }
    --looking_;
    if (ready_.empty()) return std::nullopt;
    storage::RunRecord run = std::move(ready_.front());
    ready_.pop_front();
    return run;
  }

 private:
  storage::Storage& storage_;
  storage::StudyId study_;
  storage::WorkerId worker_;
  const std::optional<std::string>& step_;
  std::mutex mutex_;
  std::deque<storage::RunRecord> ready_;
  std::atomic<std::size_t> looking_{0};
};

// The drain's watcher thread, for the life of the object: heartbeats, the bar's clock, and
// `fold` (which folds Ctrl-C and abort into the flag the children poll) every 50 ms.
class Watcher {
 public:
  Watcher(storage::Storage& storage, storage::WorkerId worker,
          std::chrono::milliseconds heartbeat_interval, std::optional<Progress>& progress,
          std::function<void()> fold)
      : thread_([this, &storage, worker, heartbeat_interval, &progress, fold = std::move(fold)] {
          auto next_beat = std::chrono::steady_clock::now() + heartbeat_interval;
          auto next_draw = std::chrono::steady_clock::now() + std::chrono::seconds(1);
          std::unique_lock lock(mutex_);
          while (!done_) {
            wake_.wait_for(lock, std::chrono::milliseconds(50));
            fold();
            const auto now = std::chrono::steady_clock::now();
            if (now >= next_beat) {
              try {
                storage.heartbeat(worker);
              } catch (...) {  // a missed beat only risks a re-run on another host, never a loss
              }
              next_beat = now + heartbeat_interval;
            }
            if (progress && now >= next_draw) {
              progress->redraw();
              next_draw = now + std::chrono::seconds(1);
            }
          }
        }) {}
  ~Watcher() {
    {
      std::lock_guard lock(mutex_);
      done_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  Watcher(const Watcher&) = delete;
  Watcher& operator=(const Watcher&) = delete;

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::thread thread_;  // last: started once the members it uses exist
};

// A batch system stops a job by signalling every process in it at once (scancel, preemption,
// time limit): the SLAM process can die of that SIGTERM a moment before this worker's own
// handler runs. Such a run was stopped, not failed; storing it as a crash would score the
// config with the scheduler's decision. Waits up to half a second for our own flag to say so.
void mark_stopped_with_the_worker(storage::RunResultRecord& record,
                                  const std::atomic<bool>& cancel) {
  if (!record.signal ||
      (*record.signal != SIGTERM && *record.signal != SIGINT && *record.signal != SIGHUP))
    return;
  for (int i = 0; i < 50 && !cancel.load(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (cancel.load()) {
    record.outcome = target::Outcome::interrupted;
    record.cause = "stopped with this worker (" + record.cause + ")";
  }
}

}  // namespace

std::atomic<bool>& interrupt_flag() {
  return g_interrupted;
}

InterruptGuard::InterruptGuard() {
  g_interrupted.store(false);
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: blocking waits return and see the flag
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

InterruptGuard::~InterruptGuard() {
  ::signal(SIGINT, SIG_DFL);
  ::signal(SIGTERM, SIG_DFL);
}

storage::RunResultRecord to_record(const target::RunResult& result) {
  storage::RunResultRecord record;
  record.outcome = result.outcome;
  record.cause = result.cause;
  record.exit_code = result.exit_code;
  record.signal = result.signal;
  record.metrics = result.metrics;
  if (!result.target_stats.is_null() && !result.target_stats.empty())
    record.metrics["target_stats"] = result.target_stats;
  record.wall_seconds = result.process.wall_seconds;
  record.cpu_seconds = result.process.cpu_seconds;
  record.peak_rss_kb = result.process.peak_rss_kb;
  record.workdir = result.workdir.string();
  record.stdout_log = result.stdout_log.string();
  record.stderr_log = result.stderr_log.string();
  record.trajectory = result.trajectory_file.string();
  record.stderr_tail = result.stderr_tail;
  return record;
}

Executor::Executor(storage::Storage& storage, ExecutorOptions options)
    : storage_(storage), options_(std::move(options)) {
  if (options_.jobs == 0) options_.jobs = std::max(1u, std::thread::hardware_concurrency());
  if (options_.work_root.empty()) options_.work_root = "slamtune-runs";
}

storage::RunResultRecord Executor::run_claimed(const storage::RunRecord& run,
                                               const storage::TrialRecord& trial,
                                               const RunResolver& resolve,
                                               target::GroundTruthCache& truths,
                                               const std::atomic<bool>& stop,
                                               const std::atomic<bool>& cancel) const {
  RunContext context = resolve(run, trial);
  target::RunOptions run_options;
  run_options.seed = run.spec.seed;
  run_options.fidelity = run.spec.fidelity;
  run_options.workdir = options_.work_root / ("run-" + std::to_string(run.id));
  run_options.cancel = &stop;
  target::RunResult result = context.target->run(context.config, context.sequence, run_options);
  target::score_run(result, context.sequence, truths, options_.score);
  storage::RunResultRecord record = to_record(result);
  mark_stopped_with_the_worker(record, cancel);
  return record;
}

ExecutorReport Executor::drain(storage::StudyId study, const RunResolver& resolve) {
  const auto start = std::chrono::steady_clock::now();
  const std::atomic<bool>& cancel = options_.cancel ? *options_.cancel : interrupt_flag();
  DrainShared shared;
  shared.report.requeued = storage_.requeue_stale_runs(study, options_.stale_after);
  const storage::StudyCounts counts = storage_.counts(study);
  std::int64_t total = 0;
  if (const auto it = counts.runs_by_state.find(storage::RunState::queued);
      it != counts.runs_by_state.end())
    total = it->second;

  const storage::WorkerInfo worker = storage_.register_worker(study);
  const bool bar = options_.progress == ProgressMode::bar ||
                   (options_.progress == ProgressMode::automatic && ::isatty(STDERR_FILENO));
  std::optional<Progress> progress;
  // A worker that waits for more (idle_exit) serves a queue that grows: no total to count to.
  if (options_.progress != ProgressMode::none)
    progress.emplace(bar, options_.idle_exit ? Progress::kUnknownTotal : total);

  TrialCache trials(storage_);
  target::GroundTruthCache truths;
  Activity activity(start);
  SharedClaim claim(storage_, study, worker.id, options_.step);

  // One thread's loop: claim, run, store, until the queue is empty (or idle long enough), the
  // user cancels, or an error aborts the drain.
  auto work = [&] {
    while (!shared.stop.load() && !cancel.load() && !shared.abort.load()) {
      std::optional<storage::RunRecord> claimed;
      try {
        ++activity.busy;
        claimed = claim.next();
        if (!claimed) --activity.busy;
      } catch (...) {
        --activity.busy;
        shared.keep_error();
        return;
      }
      if (!claimed) {
        if (!options_.idle_exit) return;
        if (activity.busy.load() == 0 && activity.idle_for() >= *options_.idle_exit) return;
        std::this_thread::sleep_for(options_.poll_interval);
        continue;
      }
      activity.touch();
      const storage::RunRecord& run = *claimed;
      storage::RunResultRecord record;
      try {
        record = run_claimed(run, trials.get(run.trial), resolve, truths, shared.stop, cancel);
      } catch (...) {
        shared.keep_error();
        record.outcome = target::Outcome::interrupted;
        record.cause = "slamtune stopped: the run could not be prepared";
      }
      bool stored = false;
      try {
        stored = record.outcome == target::Outcome::interrupted
                     ? storage_.interrupt_run(run.id, worker.id, record)
                     : storage_.finish_run(run.id, worker.id, record);
      } catch (...) {
        shared.keep_error();
      }
      shared.count(stored, record);
      if (progress && stored) progress->run_finished(run, record);
      if (progress && !stored) progress->run_refused(run, record);
      activity.touch();
      --activity.busy;
    }
  };

  {
    Watcher watcher(storage_, worker.id, options_.heartbeat_interval, progress, [&] {
      if (cancel.load() || shared.abort.load()) shared.stop = true;
    });
    std::vector<std::thread> pool;
    for (std::size_t i = 0; i < options_.jobs; ++i) pool.emplace_back(work);
    for (auto& thread : pool) thread.join();
  }
  if (progress) progress->finish();
  try {
    storage_.unregister_worker(worker.id);
  } catch (...) {
  }
  shared.report.cancelled = cancel.load();
  shared.report.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (shared.first_error) std::rethrow_exception(shared.first_error);
  return shared.report;
}

}  // namespace slamtune::exec
