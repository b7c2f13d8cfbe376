#pragma once
// Everything a study needs before its first run, checked up front: the target (its spec and
// parameter listing), the search space against the target's parameters, every sequence opened
// (frames counted, ground truth found), and the placebo parameter. Any problem is an InputError
// naming the study file (or target/sequence file) and the key, before anything runs.

#include <map>
#include <memory>

#include "method/pipeline.hpp"
#include "method/study_file.hpp"
#include "study/executor.hpp"
#include "target/target.hpp"

namespace slamtune::method {

struct PreparedStudy {
  std::unique_ptr<target::Target> target;
  PipelineSetup setup;
  std::map<std::string, target::SequenceRef> sequences;  // the full frame range of each
};

PreparedStudy prepare_study(const StudyFile& file);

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
