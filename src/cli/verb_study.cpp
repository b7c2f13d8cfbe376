// slamtune study run|status: the whole thesis pipeline from a study file, resumable, run here,
// by external workers or by a Slurm job array.
#include <iostream>

#include "cli/verb_registry.hpp"
#include "core/input_error.hpp"
#include "method/study_commands.hpp"
#include "studyfile/study_file.hpp"

namespace {

struct StudyArgs {
  std::string file;
  slamtune::method::StudyRunOptions run;
  std::string status_file;
  std::string status_storage;
};

const slamtune::cli::VerbRegistrar reg{
    40, "study", [](CLI::App& app, int& exit_code) {
      auto args = std::make_shared<StudyArgs>();
      auto* study = app.add_subcommand(
          "study",
          "Run a study file (baseline, sensitivity, train, select, test) or show its state");
      study->require_subcommand(1);
      auto* run = study->add_subcommand(
          "run", "Run every step in order, skipping what storage already holds");
      run->add_option("file", args->file, "study file (YAML)")->required();
      run->add_option("--storage", args->run.storage, "storage URL (default: the file's storage:)");
      run->add_flag("--resume", args->run.resume, "continue a study that already holds runs");
      run->add_option("--jobs,-j", args->run.jobs, "parallel runs (default: the file's workers:)");
      run->add_option("--work", args->run.work_root, "folder for run workdirs");
      run->add_option("--step", args->run.only_step, "run only this step (by name)");
      run->add_option("--executor", args->run.executor,
                      "who runs the runs: local (here), workers (slamtune worker processes "
                      "started elsewhere), slurm (a job array of workers)")
          ->check(CLI::IsMember({"local", "workers", "slurm"}))
          ->capture_default_str();
      run->add_option("--workers", args->run.workers,
                      "workers, slurm: how many workers run the runs (slurm: the tasks kept "
                      "alive); the driver keeps at least that many runs queued")
          ->check(CLI::PositiveNumber)
          ->capture_default_str();
      run->add_option("--sbatch-args", args->run.sbatch_args,
                      "slurm: more sbatch options, e.g. \"--partition=gpu --time=04:00:00\"");
      run->add_option("--worker-idle-exit", args->run.worker_idle_exit,
                      "slurm: seconds a worker waits for the next step's runs")
          ->check(CLI::NonNegativeNumber)
          ->capture_default_str();
      run->add_flag("--quiet", args->run.quiet_progress, "no progress bar");
      run->callback([args, &exit_code] {
        exit_code = slamtune::method::run_study(args->file, args->run, std::cout);
      });
      auto* status = study->add_subcommand("status", "Where a study stands, step by step");
      status->add_option("file", args->status_file, "study file (YAML)")->required();
      status->add_option("--storage", args->status_storage, "storage URL");
      status->callback([args, &exit_code] {
        std::cout << slamtune::method::study_status(args->status_file, args->status_storage);
        exit_code = slamtune::kExitOk;
      });
    }};

}  // namespace
