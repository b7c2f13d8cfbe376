#include "exec/executor.hpp"

#include <signal.h>
#include <unistd.h>

#include <condition_variable>
#include <deque>
#include <exception>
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

ExecutorReport Executor::drain(storage::StudyId study, const RunResolver& resolve) {
  const auto start = std::chrono::steady_clock::now();
  ExecutorReport report;
  const std::atomic<bool>& cancel = options_.cancel ? *options_.cancel : interrupt_flag();
  // Stops our own children when a run throws, without touching the user's flag.
  std::atomic<bool> abort{false};
  // run_process polls one flag: a watcher thread folds `cancel` and `abort` into `stop`.
  std::atomic<bool> stop{false};

  report.requeued = storage_.requeue_stale_runs(study, options_.stale_after);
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
  std::mutex report_mutex;
  std::exception_ptr first_error;

  // For idle_exit: the last time any thread claimed or finished a run, and how many are busy.
  std::atomic<std::int64_t> busy{0};
  std::atomic<std::chrono::steady_clock::rep> last_activity{start.time_since_epoch().count()};
  const auto touch = [&] {
    last_activity = std::chrono::steady_clock::now().time_since_epoch().count();
  };
  const auto idle_for = [&] {
    const auto since = std::chrono::steady_clock::time_point(
        std::chrono::steady_clock::duration(last_activity.load()));
    return std::chrono::steady_clock::now() - since;
  };

  // Threads looking for a run at the same moment share one claim: the first claims as many
  // runs as there are threads looking (one round trip to storage), the others take theirs from
  // `ready`. Every claimed run is taken by one of the threads that were looking (each of them
  // pops one once it holds the lock), so `ready` is empty when the threads end.
  std::mutex hand_out_mutex;
  std::deque<storage::RunRecord> ready;
  std::atomic<std::size_t> looking{0};
  const auto next_run = [&]() -> std::optional<storage::RunRecord> {
    ++looking;
    std::lock_guard lock(hand_out_mutex);
    try {
      if (ready.empty()) {
        for (auto& run : storage_.claim_runs(study, worker.id, std::max<std::size_t>(looking, 1),
                                             options_.step))
          ready.push_back(std::move(run));
      }
    } catch (...) {
      --looking;
      throw;
    }
    --looking;
    if (ready.empty()) return std::nullopt;
    storage::RunRecord run = std::move(ready.front());
    ready.pop_front();
    return run;
  };

  auto work = [&] {
    while (!stop.load() && !cancel.load() && !abort.load()) {
      std::optional<storage::RunRecord> claimed;
      try {
        ++busy;
        claimed = next_run();
        if (!claimed) --busy;
      } catch (...) {
        --busy;
        std::lock_guard lock(report_mutex);
        if (!first_error) first_error = std::current_exception();
        abort = true;
        return;
      }
      if (!claimed) {
        if (!options_.idle_exit) return;
        if (busy.load() == 0 && idle_for() >= *options_.idle_exit) return;
        std::this_thread::sleep_for(options_.poll_interval);
        continue;
      }
      touch();
      const storage::RunRecord& run = *claimed;
      storage::RunResultRecord record;
      try {
        const storage::TrialRecord trial = trials.get(run.trial);
        RunContext context = resolve(run, trial);
        target::RunOptions run_options;
        run_options.seed = run.spec.seed;
        run_options.fidelity = run.spec.fidelity;
        run_options.workdir = options_.work_root / ("run-" + std::to_string(run.id));
        run_options.cancel = &stop;
        target::RunResult result =
            context.target->run(context.config, context.sequence, run_options);
        target::score_run(result, context.sequence, truths, options_.score);
        record = to_record(result);
        // A batch system stops a job by signalling every process in it at once (scancel,
        // preemption, time limit): the SLAM process can die of that SIGTERM a moment before
        // this worker's own handler runs. Such a run was stopped, not failed; storing it as a
        // crash would score the config with the scheduler's decision.
        if (record.signal &&
            (*record.signal == SIGTERM || *record.signal == SIGINT || *record.signal == SIGHUP)) {
          for (int i = 0; i < 50 && !cancel.load(); ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
          if (cancel.load()) {
            record.outcome = target::Outcome::interrupted;
            record.cause = "stopped with this worker (" + record.cause + ")";
          }
        }
      } catch (...) {
        {
          std::lock_guard lock(report_mutex);
          if (!first_error) first_error = std::current_exception();
        }
        abort = true;
        record.outcome = target::Outcome::interrupted;
        record.cause = "slamtune stopped: the run could not be prepared";
      }
      bool stored = false;
      try {
        stored = record.outcome == target::Outcome::interrupted
                     ? storage_.interrupt_run(run.id, worker.id, record)
                     : storage_.finish_run(run.id, worker.id, record);
      } catch (...) {
        std::lock_guard lock(report_mutex);
        if (!first_error) first_error = std::current_exception();
        abort = true;
      }
      {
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
      if (progress && stored) progress->run_finished(run, record);
      if (progress && !stored) progress->run_refused(run, record);
      touch();
      --busy;
    }
  };

  // The watcher: heartbeats, the bar's clock, and folding Ctrl-C / abort into `stop`.
  std::mutex wake_mutex;
  std::condition_variable wake;
  bool workers_done = false;
  std::thread watcher([&] {
    auto next_beat = std::chrono::steady_clock::now() + options_.heartbeat_interval;
    auto next_draw = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    std::unique_lock lock(wake_mutex);
    while (!workers_done) {
      wake.wait_for(lock, std::chrono::milliseconds(50));
      if (cancel.load() || abort.load()) stop = true;
      const auto now = std::chrono::steady_clock::now();
      if (now >= next_beat) {
        try {
          storage_.heartbeat(worker.id);
        } catch (...) {  // a missed beat only risks a re-run on another host, never a loss
        }
        next_beat = now + options_.heartbeat_interval;
      }
      if (progress && now >= next_draw) {
        progress->redraw();
        next_draw = now + std::chrono::seconds(1);
      }
    }
  });

  std::vector<std::thread> pool;
  for (std::size_t i = 0; i < options_.jobs; ++i) pool.emplace_back(work);
  for (auto& thread : pool) thread.join();
  {
    std::lock_guard lock(wake_mutex);
    workers_done = true;
  }
  wake.notify_all();
  watcher.join();
  if (progress) progress->finish();
  try {
    storage_.unregister_worker(worker.id);
  } catch (...) {
  }
  report.cancelled = cancel.load();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (first_error) std::rethrow_exception(first_error);
  return report;
}

}  // namespace slamtune::exec
