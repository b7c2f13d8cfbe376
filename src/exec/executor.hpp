#pragma once
// Drains a study's run queue with N runs in parallel: claim a run from Storage, run the target
// in its own workdir, score it, store the result the moment it ends. A heartbeat keeps the
// worker's claims alive; runs of dead workers are re-queued when a drain starts (resume).
// Ctrl-C (see InterruptGuard) stops launching, kills the running children, marks their runs
// interrupted (queued again on the next resume) and returns cleanly.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "storage/storage.hpp"
#include "target/run_scoring.hpp"
#include "target/target.hpp"

namespace slamtune::exec {

enum class ProgressMode { automatic, bar, lines, none };  // automatic: bar on a terminal

struct ExecutorOptions {
  std::size_t jobs = 0;             // parallel runs; 0 = number of cores
  std::filesystem::path work_root;  // run workdirs: <work_root>/run-<id>
  std::chrono::milliseconds heartbeat_interval{2000};
  std::chrono::seconds stale_after{60};  // silent workers on other hosts count as dead after it
  std::optional<std::string> step;       // only runs of the trials of this step
  ProgressMode progress = ProgressMode::automatic;
  target::ScoreOptions score;
  const std::atomic<bool>* cancel = nullptr;  // default: the InterruptGuard flag
  // A worker waits for work instead of returning when the queue is empty: it returns once no
  // run has been claimed or running for this long. Unset: return at the first empty queue.
  std::optional<std::chrono::milliseconds> idle_exit;
  std::chrono::milliseconds poll_interval{250};  // how often an idle worker looks again
};

struct ExecutorReport {
  std::int64_t requeued = 0;     // stale or interrupted runs put back at the start
  std::int64_t finished = 0;     // runs this drain stored (any outcome)
  std::int64_t failed = 0;       // of those, failures (crashed, timeout, ...)
  std::int64_t interrupted = 0;  // runs stopped by Ctrl-C (queued again next time)
  std::int64_t refused = 0;      // results refused because the claim was lost
  bool cancelled = false;
  double seconds = 0.0;
};

// What the executor needs to run one claimed run: which target, which sequence (frame range
// and ground truth), which config. Callers map their trials to this; it may throw InputError.
struct RunContext {
  const target::Target* target = nullptr;
  target::SequenceRef sequence;
  Config config;
};
using RunResolver =
    std::function<RunContext(const storage::RunRecord& run, const storage::TrialRecord& trial)>;

// Converts a target's result to what Storage keeps.
storage::RunResultRecord to_record(const target::RunResult& result);

class Executor {
 public:
  Executor(storage::Storage& storage, ExecutorOptions options);

  // Re-queues stale work, then runs queued runs of `study` until none is left or cancelled.
  // An exception from the resolver or target (bad input) stops the drain: running children
  // are killed, their runs marked interrupted, and the first exception is rethrown.
  ExecutorReport drain(storage::StudyId study, const RunResolver& resolve);

 private:
  // Resolves, runs and scores one claimed run (may throw: bad input stops the drain).
  storage::RunResultRecord run_claimed(const storage::RunRecord& run,
                                       const storage::TrialRecord& trial,
                                       const RunResolver& resolve, target::GroundTruthCache& truths,
                                       const std::atomic<bool>& stop,
                                       const std::atomic<bool>& cancel) const;

  storage::Storage& storage_;
  ExecutorOptions options_;
};

// Installs SIGINT/SIGTERM handlers for its lifetime that set interrupt_flag(); a second
// Ctrl-C falls back to the default action (the children die with us through PDEATHSIG).
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
};
std::atomic<bool>& interrupt_flag();

}  // namespace slamtune::exec
