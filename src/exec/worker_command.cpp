#include "exec/worker_command.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <map>
#include <memory>
#include <thread>

#include "core/input_error.hpp"
#include "exec/executor.hpp"
#include "exec/path_map.hpp"
#include "exec/study_setup.hpp"
#include "storage/process_liveness.hpp"
#include "studyfile/study_file.hpp"

namespace slamtune::exec {
namespace {

// A study as this worker runs it: the driver's study file, read here, and everything prepared.
struct WorkerStudy {
  studyfile::StudyFile file;
  PreparedStudy prepared;
  std::filesystem::path work_root;
};

std::unique_ptr<WorkerStudy> load_worker_study(storage::Storage& storage,
                                               const storage::StudyInfo& info, const PathMap& paths,
                                               const std::string& work_root) {
  const auto recorded = info.attributes.find("study_file");
  if (recorded == info.attributes.end() || !recorded->is_string()) {
    throw InputError(storage.url(), 0,
                     fmt::format("study '{}' was not started by 'slamtune study run' (its "
                                 "record names no study file), so a worker cannot run it",
                                 info.name));
  }
  const std::filesystem::path file_path = paths.apply(recorded->get<std::string>());
  if (!std::filesystem::exists(file_path)) {
    throw InputError(file_path.string(), 0,
                     fmt::format("study '{}' names this study file, which this machine does not "
                                 "see; share the folder, or map it with --path-map FROM=TO",
                                 info.name));
  }
  auto study = std::make_unique<WorkerStudy>();
  study->file = studyfile::load_study_file(file_path);
  if (study->file.name != info.name) {
    throw InputError(file_path.string(), 1,
                     fmt::format("is the study file of '{}', but storage expects '{}' there",
                                 study->file.name, info.name));
  }
  study->prepared = prepare_study(study->file, paths);
  study->work_root =
      work_root.empty() ? default_work_root(study->file) : std::filesystem::path(work_root);
  return study;
}

std::int64_t queued_runs(storage::Storage& storage, storage::StudyId study) {
  const auto counts = storage.counts(study);
  const auto it = counts.runs_by_state.find(storage::RunState::queued);
  return it == counts.runs_by_state.end() ? 0 : it->second;
}

}  // namespace

int run_worker(const WorkerOptions& options, std::ostream& log) {
  if (options.storage.empty())
    throw InputError("--storage", 0, "a worker needs the study's storage URL");
  if (options.jobs == 0) throw InputError("--jobs", 0, "must be at least 1");
  if (!(options.idle_exit_seconds >= 0.0))
    throw InputError("--idle-exit", 0, "must be a number of seconds >= 0");
  PathMap paths;
  for (const auto& mapping : options.path_map) paths.add(mapping);
  auto storage = storage::open_storage(options.storage);
  const auto idle_limit = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::duration<double>(options.idle_exit_seconds));
  // A worker may start before its driver has created the study: it waits up to its idle limit.
  if (options.study) {
    const auto give_up = std::chrono::steady_clock::now() + idle_limit;
    while (!storage->find_study(*options.study)) {
      if (std::chrono::steady_clock::now() >= give_up) {
        throw InputError(storage->url(), 0,
                         fmt::format("holds no study '{}' (start it with 'slamtune study run "
                                     "FILE --executor workers')",
                                     *options.study));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
  }
  const std::string job = storage::this_batch_job_id();
  log << fmt::format("worker on {} pid {}{}: storage {}, {} run{} at once, exits after {} s idle\n",
                     storage::this_host_name(), ::getpid(), job.empty() ? "" : " (job " + job + ")",
                     storage->url(), options.jobs, options.jobs == 1 ? "" : "s",
                     options.idle_exit_seconds)
      << std::flush;

  exec::InterruptGuard interrupt_guard;
  std::map<std::string, std::unique_ptr<WorkerStudy>> studies;
  auto idle_since = std::chrono::steady_clock::now();
  std::int64_t total = 0;
  for (;;) {
    if (exec::interrupt_flag().load()) return kExitFailure;
    // The study to serve: the named one, or the first with queued runs.
    std::optional<storage::StudyInfo> chosen;
    if (options.study) {
      chosen = storage->find_study(*options.study);
    } else {
      for (const auto& info : storage->list_studies()) {
        if (queued_runs(*storage, info.id) > 0) {
          chosen = info;
          break;
        }
      }
    }
    if (chosen && (options.study || queued_runs(*storage, chosen->id) > 0)) {
      auto& entry = studies[chosen->name];
      if (!entry) entry = load_worker_study(*storage, *chosen, paths, options.work_root);
      exec::ExecutorOptions executor_options;
      executor_options.jobs = options.jobs;
      executor_options.work_root = entry->work_root;
      executor_options.progress =
          options.quiet ? exec::ProgressMode::none : exec::ProgressMode::lines;
      executor_options.score.alignment =
          entry->file.align == "sim3" ? traj::AlignmentType::sim3 : traj::AlignmentType::se3;
      // A named study is waited on for the whole idle limit; with several, the worker looks
      // at the others after a short pause.
      executor_options.idle_exit =
          options.study ? idle_limit : std::min(idle_limit, std::chrono::milliseconds(2000));
      exec::Executor executor(*storage, executor_options);
      const WorkerStudy& running = *entry;
      const auto report = executor.drain(
          chosen->id, [&running](const storage::RunRecord& run, const storage::TrialRecord& trial) {
            return resolve_run(running.prepared, run, trial);
          });
      total += report.finished;
      if (report.cancelled) return kExitFailure;
      if (report.finished > 0) idle_since = std::chrono::steady_clock::now();
      if (options.study) break;  // drain waited for the idle limit itself
    }
    if (std::chrono::steady_clock::now() - idle_since >= idle_limit) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  log << fmt::format("worker: idle for {} s, {} run{} done; exiting\n", options.idle_exit_seconds,
                     total, total == 1 ? "" : "s")
      << std::flush;
  return kExitOk;
}

}  // namespace slamtune::exec
