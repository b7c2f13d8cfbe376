#pragma once
// Everything a study needs before its first run, checked up front: the target (its spec and
// parameter listing), the search space against the target's parameters, every sequence opened
// (frames counted, ground truth found), and the placebo parameter. Any problem is an InputError
// naming the study file (or target/sequence file) and the key, before anything runs.

#include <map>
#include <memory>

#include "exec/executor.hpp"
#include "exec/path_map.hpp"
#include "exec/run_executor.hpp"
#include "exec/study_inputs.hpp"
#include "studyfile/study_file.hpp"
#include "target/target.hpp"
#include "target/target_spec.hpp"

namespace slamtune::exec {

struct PreparedStudy {
  target::TargetSpec target_spec;  // what `target` was made from (paths mapped)
  std::unique_ptr<target::Target> target;
  StudyInputs setup;
  std::map<std::string, target::SequenceRef> sequences;  // the full frame range of each
};

// `paths` rewrites every path the study names, for a worker that mounts them elsewhere.
PreparedStudy prepare_study(const studyfile::StudyFile& file, const PathMap& paths = {});

// Throws InputError naming the study (or target) file's `executable:` line when the target's
// program cannot be started here: called before the first run of a study run on this machine.
void require_startable_target(const studyfile::StudyFile& file, const PreparedStudy& prepared);

// What the executor needs to run a stored run of a prepared study: its target, its sequence
// (a multi-fidelity run uses a prefix of the range) and its trial's config. Throws InputError
// when the run names a sequence the study file no longer defines.
exec::RunContext resolve_run(const PreparedStudy& prepared, const storage::RunRecord& run,
                             const storage::TrialRecord& trial);

// Where a study's runs keep their workdirs unless told otherwise: <study file dir>/<study>-runs.
std::filesystem::path default_work_root(const studyfile::StudyFile& file);

// The local Executor behind the RunExecutor interface: runs of a step in parallel,
// each in its own workdir under `work_root`, scored against the sequence's ground truth.
class ProcessRunExecutor : public RunExecutor {
 public:
  ProcessRunExecutor(storage::Storage& storage, const PreparedStudy& prepared,
                     exec::ExecutorOptions options);
  bool execute(storage::StudyId study, const std::string& step) override;

 private:
  storage::Storage& storage_;
  const PreparedStudy& prepared_;
  exec::ExecutorOptions options_;
};

}  // namespace slamtune::exec
