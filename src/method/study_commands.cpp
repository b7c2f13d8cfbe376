#include "method/study_commands.hpp"

#include <fmt/format.h>

#include "core/input_error.hpp"
#include "method/pipeline.hpp"
#include "method/study_setup.hpp"
#include "study/executor.hpp"

namespace slamtune::method {

namespace {

std::string storage_url(const StudyFile& file, const std::string& override_url) {
  return override_url.empty() ? file.storage : override_url;
}

}  // namespace

int run_study(const std::filesystem::path& study_file, const StudyRunOptions& options,
              std::ostream& log) {
  return run_study(load_study_file(study_file), options, log);
}

int run_study(StudyFile file, const StudyRunOptions& options, std::ostream& log) {
  const std::filesystem::path study_file = file.path;
  if (options.jobs > 0) file.workers = options.jobs;
  // Every check that needs the target or the data happens here, before any run.
  const PreparedStudy prepared = prepare_study(file);
  auto storage = study::open_storage(storage_url(file, options.storage));
  study::ExecutorOptions executor_options;
  executor_options.jobs = file.workers;
  executor_options.work_root =
      options.work_root.empty()
          ? std::filesystem::absolute(study_file).parent_path() / (file.name + "-runs")
          : std::filesystem::path(options.work_root);
  executor_options.progress =
      options.quiet_progress ? study::ProgressMode::none : study::ProgressMode::automatic;
  executor_options.score.alignment =
      file.align == "sim3" ? traj::AlignmentType::sim3 : traj::AlignmentType::se3;
  ProcessRunExecutor executor(*storage, prepared, executor_options);
  const bool resume = options.resume || !options.only_step.empty();
  study::InterruptGuard interrupt_guard;
  Pipeline pipeline(file, prepared.setup, *storage, executor, log, resume);
  log << fmt::format("study '{}': storage {}, {} parallel runs, workdirs in {}\n", file.name,
                     storage->url(), file.workers, executor_options.work_root.string())
      << std::flush;
  try {
    pipeline.run(options.only_step);
  } catch (const PipelineCancelled& e) {
    log << fmt::format("study '{}': {}\n", file.name, e.what()) << std::flush;
    return kExitFailure;
  }
  return kExitOk;
}

StudyResults load_study_results(const StudyFile& file, const std::string& storage) {
  auto opened = study::open_storage(storage_url(file, storage));
  if (!opened->find_study(file.name)) {
    throw InputError(file.path.string(), 1,
                     fmt::format("storage {} holds no study '{}' (run 'slamtune study run {}' "
                                 "first, or pass --storage)",
                                 opened->url(), file.name, file.path.string()));
  }
  return collect_results(file, *opened);
}

std::string study_status(const std::filesystem::path& study_file, const std::string& storage) {
  const auto file = load_study_file(study_file);
  auto opened = study::open_storage(storage_url(file, storage));
  const auto info = opened->find_study(file.name);
  std::string out = fmt::format("study '{}' in {}\n", file.name, opened->url());
  if (!info) return out + "not started\n";
  out += fmt::format("{:<14} {:<8} {:>7} {:>8} {:>8} {:>8}  {}\n", "step", "state", "trials",
                     "finished", "queued", "running", "failures");
  for (const auto& step : file.steps) {
    const std::string name = step_name(step);
    const bool done = step_done(*opened, info->id, name);
    const auto trials = opened->list_trials(info->id, name);
    study::RunFilter filter;
    filter.step = name;
    const auto runs = opened->list_runs(info->id, filter);
    std::size_t finished = 0, queued = 0, running = 0;
    std::map<std::string, std::size_t> failures;
    for (const auto& run : runs) {
      if (run.state == study::RunState::finished) {
        ++finished;
        if (run.result && target::is_failure(run.result->outcome)) {
          ++failures[std::string(target::to_string(run.result->outcome))];
        }
      } else if (run.state == study::RunState::running) {
        ++running;
      } else {
        ++queued;
      }
    }
    std::string failure_text;
    for (const auto& [outcome, n] : failures) {
      failure_text += fmt::format("{}{} {}", failure_text.empty() ? "" : ", ", n, outcome);
    }
    const std::string state =
        done ? "done" : (runs.empty() && trials.empty() ? "pending" : "partial");
    out += fmt::format("{:<14} {:<8} {:>7} {:>8} {:>8} {:>8}  {}\n", name, state, trials.size(),
                       finished, queued, running, failure_text.empty() ? "-" : failure_text);
  }
  return out;
}

}  // namespace slamtune::method
