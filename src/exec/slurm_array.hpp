#pragma once
// The Slurm side of `study run --executor slurm`: submits workers as a job array with sbatch,
// watches its tasks with squeue (and sacct, when the cluster keeps accounting), and cancels
// them with scancel. Every call is one of Slurm's own commands, run as a black box: slamtune
// needs no Slurm library and works with any Slurm the login node has.

#include <chrono>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace slamtune::exec {

struct SlurmArrayOptions {
  std::string job_name = "slamtune";
  std::filesystem::path log_dir;         // batch scripts and the tasks' output: slurm-%A_%a.out
  std::vector<std::string> sbatch_args;  // passed to sbatch as they are (--partition, --time ...)
  // Exported by the batch script before it starts the worker (PGPASSFILE), whatever sbatch's
  // --export; the script is written at mode 0600.
  std::vector<std::pair<std::string, std::string>> environment;
  std::chrono::seconds command_timeout{60};
};

struct EndedTask {
  std::string task;   // "JOB_TASK", as a worker records it (SLURM_ARRAY_JOB_ID_SLURM_ARRAY_TASK_ID)
  std::string state;  // from sacct (CANCELLED, NODE_FAIL, TIMEOUT, PREEMPTED ...), "" if unknown
};

class SlurmArray {
 public:
  explicit SlurmArray(SlurmArrayOptions options);
  ~SlurmArray();  // cancels every job it submitted that is still there
  SlurmArray(const SlurmArray&) = delete;
  SlurmArray& operator=(const SlurmArray&) = delete;

  // Submits `tasks` array tasks, each running `command` (argv, quoted for the batch shell).
  // Returns the job id; throws std::runtime_error with sbatch's own message when it refuses.
  std::string submit(int tasks, const std::vector<std::string>& command);
  // Asks sbatch whether it would take such an array (--test-only: nothing is queued), so that
  // a bad --sbatch-args or Slurm set-up fails before the study starts. Throws InputError with
  // sbatch's reason.
  void check(int tasks, const std::vector<std::string>& command);
  // Tasks of our jobs that squeue still lists (pending or running). A task that was listed (or
  // submitted) and is no longer is returned once by ended() instead.
  std::set<std::string> live();
  std::vector<EndedTask> ended();
  void cancel_all();
  int submitted_tasks() const { return submitted_tasks_; }
  const std::vector<std::string>& jobs() const { return jobs_; }

 private:
  std::string run(const std::vector<std::string>& argv, int* exit_code);
  std::vector<std::string> sbatch_argv(int tasks, const std::filesystem::path& script,
                                       bool test_only) const;
  std::filesystem::path write_script(const std::vector<std::string>& command);
  void refresh();

  SlurmArrayOptions options_;
  std::vector<std::string> jobs_;
  std::set<std::string> known_;  // tasks submitted and not yet reported as ended
  std::set<std::string> live_;
  std::vector<EndedTask> ended_;
  int submitted_tasks_ = 0;
  int scripts_ = 0;
};

// Splits --sbatch-args as a shell would (quotes, backslashes), without running anything.
std::vector<std::string> split_arguments(const std::string& text);

}  // namespace slamtune::exec
