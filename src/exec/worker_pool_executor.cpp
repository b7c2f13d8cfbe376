#include "exec/worker_pool_executor.hpp"

#include <fmt/format.h>

#include <thread>

#include "exec/executor.hpp"

namespace slamtune::exec {

WorkerPoolExecutor::WorkerPoolExecutor(storage::Storage& storage, WorkerPoolOptions options,
                                       std::ostream& log)
    : storage_(storage), options_(std::move(options)), log_(log) {
  if (options_.slurm) {
    slurm_ = std::make_unique<exec::SlurmArray>(*options_.slurm);
    slurm_->check(options_.workers, options_.command);
  }
  if (options_.max_resubmits == 0) options_.max_resubmits = 10 * options_.workers;
}

WorkerPoolExecutor::~WorkerPoolExecutor() {
  if (slurm_ && !slurm_->jobs().empty()) {
    std::string jobs;
    for (const auto& job : slurm_->jobs()) jobs += (jobs.empty() ? "" : ", ") + job;
    log_ << fmt::format("slurm: cancelling job {}\n", jobs) << std::flush;
  }
}

void WorkerPoolExecutor::keep_slurm_workers(storage::StudyId study, std::int64_t queued) {
  const auto live = slurm_->live();
  // A task that left the queue holds nothing any more: its worker rows are marked stopped, so
  // the requeue below gives its runs to the others at once instead of after the stale limit.
  const auto ended = slurm_->ended();
  if (!ended.empty()) {
    // The latest workers are enough: an ended task's worker registered after it started.
    const auto workers = storage_.list_workers(study, 10 * options_.workers + 100);
    for (const auto& task : ended) {
      for (const auto& worker : workers) {
        if (worker.worker.job_id == task.task && !worker.stopped_at) {
          storage_.mark_worker_lost(worker.worker.id);
          if (worker.running > 0)
            log_ << fmt::format("slurm: task {} ended{} holding {} run(s); re-queued\n", task.task,
                                task.state.empty() ? "" : " (" + task.state + ")", worker.running)
                 << std::flush;
        }
      }
    }
  }
  const int alive = static_cast<int>(live.size());
  const int wanted = static_cast<int>(std::min<std::int64_t>(options_.workers, queued));
  if (alive >= wanted) return;
  if (slurm_->submitted_tasks() + (wanted - alive) > options_.max_resubmits + options_.workers) {
    throw std::runtime_error(fmt::format(
        "slurm: {} worker tasks were submitted and they keep ending while runs remain; see "
        "their output in {}",
        slurm_->submitted_tasks(), options_.slurm->log_dir.string()));
  }
  const auto job = slurm_->submit(wanted - alive, options_.command);
  log_ << fmt::format("slurm: submitted job {} ({} worker{}; output in {})\n", job, wanted - alive,
                      wanted - alive == 1 ? "" : "s", options_.slurm->log_dir.string())
       << std::flush;
}

std::size_t WorkerPoolExecutor::slots(storage::StudyId study) {
  const auto asked = static_cast<std::size_t>(std::max(options_.workers, 1)) *
                     static_cast<std::size_t>(std::max(options_.jobs_per_worker, 1));
  // A worker row does not say how many slots it has: each working one counts as one.
  std::size_t working = 0;
  for (const auto& worker : storage_.list_workers(study, 10 * options_.workers + 100))
    if (!worker.stopped_at) ++working;
  return std::max(asked, working);
}

bool WorkerPoolExecutor::execute(storage::StudyId study, const std::string& step) {
  return wait(study, step, [](std::int64_t) { return false; });
}

bool WorkerPoolExecutor::advance(storage::StudyId study, const std::string& step,
                                 std::int64_t queued_since) {
  // Without an earlier return to count from, the first look is the baseline.
  std::optional<std::int64_t> baseline;
  if (last_unfinished_) baseline = *last_unfinished_ + queued_since;
  return wait(study, step, [&](std::int64_t unfinished) {
    if (!baseline) baseline = unfinished;
    return unfinished < *baseline;
  });
}

bool WorkerPoolExecutor::wait(storage::StudyId study, const std::string& step,
                              const std::function<bool(std::int64_t)>& enough) {
  const auto& cancel = exec::interrupt_flag();
  if (!next_status_) next_status_ = std::chrono::steady_clock::now() + options_.status_every;
  auto poll = options_.poll_min;
  std::int64_t last_unfinished = -1;
  auto next_requeue = std::chrono::steady_clock::now();
  for (;;) {
    if (cancel.load()) {
      if (slurm_) slurm_->cancel_all();
      return false;
    }
    // Dead workers are looked for once a second, not at every poll: it reads /proc for each
    // worker of this host.
    if (std::chrono::steady_clock::now() >= next_requeue) {
      storage_.requeue_stale_runs(study, options_.stale_after);
      next_requeue = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    }
    const auto unfinished = storage_.unfinished_runs(study);
    const auto count = [&](storage::RunState state) {
      const auto it = unfinished.find(state);
      return it == unfinished.end() ? std::int64_t{0} : it->second;
    };
    const auto queued = count(storage::RunState::queued) + count(storage::RunState::interrupted);
    const auto running = count(storage::RunState::running);
    if ((queued == 0 && running == 0) || enough(queued + running)) {
      last_unfinished_ = queued + running;
      return true;
    }
    if (slurm_) {
      keep_slurm_workers(study, queued);
    } else if (!told_how_to_start_ && running == 0) {
      told_how_to_start_ = true;
      log_ << fmt::format(
                  "[{}] {} runs wait for workers: start some with 'slamtune worker "
                  "--storage {} --study {}' on machines that see the sequences\n",
                  step, queued, storage_.url(),
                  options_.study_name.empty() ? "NAME" : options_.study_name)
           << std::flush;
    }
    if (std::chrono::steady_clock::now() >= *next_status_) {
      if (!options_.quiet)
        log_ << fmt::format("[{}] {} running, {} queued\n", step, running, queued) << std::flush;
      next_status_ = std::chrono::steady_clock::now() + options_.status_every;
    }
    // Fast while runs are finishing, slower while nothing changes.
    poll = queued + running != last_unfinished ? options_.poll_min
                                               : std::min(poll * 2, options_.poll_max);
    last_unfinished = queued + running;
    std::this_thread::sleep_for(poll);
  }
}

}  // namespace slamtune::exec
