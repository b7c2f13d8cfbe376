#pragma once
// What the study verbs do, kept out of the CLI files: run a study (all steps or one), say where
// it stands, and load its results for exports and reports.

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

#include "method/study_results.hpp"
#include "studyfile/study_file.hpp"

namespace slamtune::method {

struct StudyRunOptions {
  std::string storage;    // overrides the file's storage: URL
  bool resume = false;    // continue a study that already holds runs
  std::size_t jobs = 0;   // parallel runs; 0: the file's workers
  std::string work_root;  // run workdirs; default <study file dir>/<study>-runs
  std::string only_step;  // run only this step (by name); earlier steps must be stored
  bool quiet_progress = false;
  // Who runs the runs: "local" (this process, `jobs` at once), "workers" (external
  // `slamtune worker` processes; this one only drives) or "slurm" (workers submitted as a job
  // array of `workers` tasks with sbatch, `sbatch_args` passed on).
  std::string executor = "local";
  int workers = 2;
  std::string sbatch_args;
  double worker_idle_exit = 300.0;  // seconds a Slurm worker waits for the next step's runs
};

// Reads the file, prepares target/space/sequences (all checks before any run), runs the steps.
// Returns the exit code: 0, or 1 when interrupted (resumable).
int run_study(const std::filesystem::path& study_file, const StudyRunOptions& options,
              std::ostream& log);
// The same on a study file already read (a verb may add or adjust a step first).
int run_study(studyfile::StudyFile file, const StudyRunOptions& options, std::ostream& log);

// A table of the steps: done or not, trials, runs by state and failures by outcome.
std::string study_status(const std::filesystem::path& study_file, const std::string& storage);

StudyResults load_study_results(const studyfile::StudyFile& file, const std::string& storage);

}  // namespace slamtune::method
