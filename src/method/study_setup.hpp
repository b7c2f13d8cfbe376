#pragma once
// Everything a study needs before its first run, checked up front: the target (its spec and
// parameter listing), the search space against the target's parameters, every sequence opened
// (frames counted, ground truth found), and the placebo parameter. Any problem is an InputError
// naming the study file (or target/sequence file) and the key, before anything runs.

#include <map>
#include <memory>

#include "method/path_map.hpp"
#include "method/pipeline.hpp"
#include "method/study_file.hpp"
#include "study/executor.hpp"
#include "target/target.hpp"
#include "target/target_spec.hpp"

namespace slamtune::method {

struct PreparedStudy {
  target::TargetSpec target_spec;  // what `target` was made from (paths mapped)
  std::unique_ptr<target::Target> target;
  PipelineSetup setup;
  std::map<std::string, target::SequenceRef> sequences;  // the full frame range of each
};

// `paths` rewrites every path the study names, for a worker that mounts them elsewhere.
PreparedStudy prepare_study(const StudyFile& file, const PathMap& paths = {});

// Throws InputError naming the study (or target) file's `executable:` line when the target's
// program cannot be started here: called before the first run of a study run on this machine.
void require_startable_target(const StudyFile& file, const PreparedStudy& prepared);

// What the executor needs to run a stored run of a prepared study: its target, its sequence
// (a multi-fidelity run uses a prefix of the range) and its trial's config. Throws InputError
// when the run names a sequence the study file no longer defines.
study::RunContext resolve_run(const PreparedStudy& prepared, const study::RunRecord& run,
                              const study::TrialRecord& trial);

// Where a study's runs keep their workdirs unless told otherwise: <study file dir>/<study>-runs.
std::filesystem::path default_work_root(const StudyFile& file);

// The study layer's Executor behind the pipeline's RunExecutor: runs of a step in parallel,
// each in its own workdir under `work_root`, scored against the sequence's ground truth.
class ProcessRunExecutor : public RunExecutor {
 public:
  ProcessRunExecutor(study::Storage& storage, const PreparedStudy& prepared,
                     study::ExecutorOptions options);
  bool execute(study::StudyId study, const std::string& step) override;

 private:
  study::Storage& storage_;
  const PreparedStudy& prepared_;
  study::ExecutorOptions options_;
};

}  // namespace slamtune::method
