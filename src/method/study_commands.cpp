#include "method/study_commands.hpp"

#include <fmt/format.h>

#include <chrono>

#include "core/input_error.hpp"
#include "exec/executor.hpp"
#include "exec/study_setup.hpp"
#include "exec/worker_pool_executor.hpp"
#include "exec/worker_processes.hpp"
#include "method/pipeline.hpp"
#include "storage/postgres_password.hpp"

namespace slamtune::method {

namespace {

std::string storage_url(const studyfile::StudyFile& file, const std::string& override_url) {
  return override_url.empty() ? file.storage : override_url;
}

// The program workers run: this one (slamtune-full when started through slamtune), by its
// absolute path, which a cluster's nodes see through the shared file system.
std::string self_executable() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("slamtune") : self.string();
}

// Who worked on the study, one row per process (worker_processes): the live ones first, then
// the most recent stopped ones (a long study on a cluster has had hundreds).
std::string workers_table(std::vector<storage::WorkerRow> rows) {
  if (rows.empty()) return "";
  std::reverse(rows.begin(), rows.end());  // registration order
  const auto processes = exec::worker_processes(rows);
  const double now =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  std::vector<const exec::WorkerProcess*> shown;
  for (const auto& p : processes)
    if (!p.row.stopped_at) shown.push_back(&p);
  constexpr std::size_t kStoppedShown = 10;
  std::size_t stopped = 0;
  for (auto it = processes.rbegin(); it != processes.rend(); ++it) {
    if (!it->row.stopped_at) continue;
    if (++stopped <= kStoppedShown) shown.push_back(&*it);
  }
  std::string out = fmt::format(
      "\nworker processes ({} in all)\n{:>6} {:<20} {:>8} {:<12} {:>9} {:>7} "
      "{:>14}  {:<14} {}\n",
      processes.size(), "id", "host", "pid", "job", "runs done", "running", "last heartbeat",
      "state", "batches");
  for (const auto* p : shown) {
    const auto& w = p->row;
    out +=
        fmt::format("{:>6} {:<20} {:>8} {:<12} {:>9} {:>7} {:>12.0f} s  {:<14} {}\n", w.worker.id,
                    w.worker.host, w.worker.pid, w.worker.job_id.empty() ? "-" : w.worker.job_id,
                    w.finished, w.running, std::max(0.0, now - w.worker.heartbeat_at),
                    w.lost()       ? "stopped (lost)"
                    : w.stopped_at ? "stopped"
                                   : "working",
                    p->registrations);
  }
  if (stopped > kStoppedShown)
    out += fmt::format("... and {} more stopped worker processes\n", stopped - kStoppedShown);
  return out;
}

}  // namespace

int run_study(const std::filesystem::path& study_file, const StudyRunOptions& options,
              std::ostream& log) {
  return run_study(studyfile::load_study_file(study_file), options, log);
}

int run_study(studyfile::StudyFile file, const StudyRunOptions& options, std::ostream& log) {
  if (options.jobs > 0) file.workers = options.jobs;
  // Every check that needs the target or the data happens here, before any run.
  const exec::PreparedStudy prepared = exec::prepare_study(file);
  // Runs here need the program here; workers elsewhere check it where they run.
  if (options.executor == "local") exec::require_startable_target(file, prepared);
  auto storage = storage::open_storage(storage_url(file, options.storage));
  exec::ExecutorOptions executor_options;
  executor_options.jobs = file.workers;
  executor_options.work_root = options.work_root.empty()
                                   ? exec::default_work_root(file)
                                   : std::filesystem::absolute(options.work_root);
  executor_options.progress =
      options.quiet_progress ? exec::ProgressMode::none : exec::ProgressMode::automatic;
  executor_options.score.alignment =
      file.align == "sim3" ? traj::AlignmentType::sim3 : traj::AlignmentType::se3;
  std::unique_ptr<exec::RunExecutor> executor;
  std::string who_runs;
  if (options.executor == "local") {
    executor = std::make_unique<exec::ProcessRunExecutor>(*storage, prepared, executor_options);
    who_runs = fmt::format("{} parallel runs", file.workers);
  } else if (options.executor == "workers" || options.executor == "slurm") {
    if (options.workers < 1) throw InputError("--workers", 0, "must be at least 1");
    exec::WorkerPoolOptions pool;
    pool.workers = options.workers;
    pool.quiet = options.quiet_progress;
    pool.study_name = file.name;
    if (options.executor == "slurm") {
      if (storage->url().starts_with("sqlite:")) {
        log << "warning: SQLite storage is safe only when every worker runs on this machine; "
               "on a cluster use postgresql://USER@HOST:PORT/DB\n";
      }
      exec::SlurmArrayOptions slurm;
      slurm.job_name = "slamtune-" + file.name;
      slurm.log_dir = executor_options.work_root / "slurm";
      slurm.sbatch_args = exec::split_arguments(options.sbatch_args);
      // The password stays off the tasks' command lines (`ps` shows them to every user) and
      // out of their world-readable scripts: a 0600 pgpass file beside the logs holds it.
      const auto secret = storage::separate_password(storage_url(file, options.storage));
      if (secret.password) {
        std::filesystem::create_directories(slurm.log_dir);
        const auto pgpass = slurm.log_dir / "worker.pgpass";
        storage::write_private_file(pgpass, secret.pgpass_line + "\n");
        slurm.environment.emplace_back("PGPASSFILE", pgpass.string());
      }
      pool.slurm = slurm;
      pool.command = {self_executable(), "worker",
                      "--storage",       secret.url,
                      "--study",         file.name,
                      "--work",          executor_options.work_root.string(),
                      "--idle-exit",     fmt::format("{}", options.worker_idle_exit)};
      who_runs =
          fmt::format("{} Slurm workers (output in {})", options.workers, slurm.log_dir.string());
    } else {
      who_runs = fmt::format("external workers (runs queued for {} at least)", options.workers);
    }
    executor = std::make_unique<exec::WorkerPoolExecutor>(*storage, pool, log);
  } else {
    throw InputError(
        "--executor", 0,
        fmt::format("unknown executor '{}'; use local, workers or slurm", options.executor));
  }
  const bool resume = options.resume || !options.only_step.empty();
  exec::InterruptGuard interrupt_guard;
  Pipeline pipeline(file, prepared.setup, *storage, *executor, log, resume);
  // The driver's workdir root is recorded, so workers started by hand put runs in the same place.
  log << fmt::format("study '{}': storage {}, {}, workdirs in {}\n", file.name, storage->url(),
                     who_runs, executor_options.work_root.string())
      << std::flush;
  try {
    pipeline.run(options.only_step);
  } catch (const PipelineCancelled& e) {
    log << fmt::format("study '{}': {}\n", file.name, e.what()) << std::flush;
    return kExitFailure;
  }
  return pipeline.found_failing_config() ? kExitFailure : kExitOk;
}

// The reading verbs (status, export, report, recommend, importance) open the storage read-only,
// as serve does: a storage that does not exist is an error, never created empty.
StudyResults load_study_results(const studyfile::StudyFile& file, const std::string& storage) {
  auto opened = storage::open_storage_read_only(storage_url(file, storage));
  if (!opened->find_study(file.name)) {
    throw InputError(file.path.string(), 1,
                     fmt::format("storage {} holds no study '{}' (run 'slamtune study run {}' "
                                 "first, or pass --storage)",
                                 opened->url(), file.name, file.path.string()));
  }
  return collect_results(file, *opened);
}

std::string study_status(const std::filesystem::path& study_file, const std::string& storage) {
  const auto file = studyfile::load_study_file(study_file);
  auto opened = storage::open_storage_read_only(storage_url(file, storage));
  const auto info = opened->find_study(file.name);
  std::string out = fmt::format("study '{}' in {}\n", file.name, opened->url());
  if (!info) return out + "not started\n";
  out += fmt::format("{:<14} {:<8} {:>7} {:>8} {:>8} {:>8}  {}\n", "step", "state", "trials",
                     "finished", "queued", "running", "failures");
  // Aggregates from storage, not the runs themselves: a study of a million runs answers as
  // fast as a small one (Optuna #760).
  std::map<std::string, storage::StepSummary> summaries;
  for (auto& summary : opened->step_summaries(info->id)) summaries[summary.step] = summary;
  for (const auto& step : file.steps) {
    const std::string name = step_name(step);
    const bool done = step_done(*opened, info->id, name);
    const auto it = summaries.find(name);
    const storage::StepSummary summary =
        it == summaries.end() ? storage::StepSummary{} : it->second;
    std::map<std::string, std::int64_t> failures;
    if (summary.failed > 0) {
      for (const auto& cause : opened->failure_causes(info->id, name, 1000))
        failures[std::string(target::to_string(cause.outcome))] += cause.runs;
    }
    std::string failure_text;
    for (const auto& [outcome, n] : failures) {
      failure_text += fmt::format("{}{} {}", failure_text.empty() ? "" : ", ", n, outcome);
    }
    const auto runs = summary.queued + summary.running + summary.finished;
    const std::string state =
        done ? "done" : (runs == 0 && summary.trials == 0 ? "pending" : "partial");
    out += fmt::format("{:<14} {:<8} {:>7} {:>8} {:>8} {:>8}  {}\n", name, state, summary.trials,
                       summary.finished, summary.queued, summary.running,
                       failure_text.empty() ? "-" : failure_text);
  }
  // Where repeats were copies of one run (method/repeat_copies.hpp), as each step stored it.
  for (const auto& step : file.steps) {
    const std::string name = step_name(step);
    const auto summary = opened->study_value(info->id, done_key(name));
    if (!summary || !summary->is_object()) continue;
    if (summary->value("deterministic_target", false)) {
      out += fmt::format(
          "{}: the target is deterministic: every config's first two repeats on "
          "every sequence were bit-identical, so each sequence is one observation "
          "and no further seeds were run\n",
          name);
      continue;
    }
    const auto it = summary->find("deterministic");
    if (it == summary->end() || !it->is_object()) continue;
    const auto copies = it->value("deterministic_pairs", std::int64_t{0});
    if (copies > 0) {
      out += fmt::format(
          "{}: deterministic on {} of {} (config, sequence) pairs: their first two "
          "repeats were bit-identical, so their further repeats were not run\n",
          name, copies, it->value("pairs", std::int64_t{0}));
    }
  }
  // Bounded: a long cluster study has had thousands of workers.
  out += workers_table(opened->list_workers(info->id, 1000));
  return out;
}

}  // namespace slamtune::method
