#pragma once
// The thesis pipeline as resumable steps over a Storage: baseline, sensitivity, train, select,
// test. Each step creates its trials and runs idempotently (storage returns what it already
// holds), lets a exec::RunExecutor drain what is still queued, and reads its answer back from
// storage; so a killed study, run again with --resume, redoes nothing it had finished.
//
// The pipeline knows nothing about processes: an exec::RunExecutor runs queued runs (the exec
// layer's executors in production, a model of a SLAM system in tests).

#include <filesystem>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "core/search_space.hpp"
#include "exec/run_executor.hpp"
#include "exec/study_inputs.hpp"
#include "method/study_results.hpp"
#include "storage/storage.hpp"
#include "studyfile/study_file.hpp"

namespace slamtune::method {

// Thrown when the executor was cancelled: the study stopped cleanly and can be resumed.
struct PipelineCancelled : std::runtime_error {
  PipelineCancelled() : std::runtime_error("interrupted; run again with --resume to continue") {}
};

class Pipeline {
 public:
  // Opens (or creates) the study in storage. Without `resume`, a study that already holds runs
  // is an InputError (so two studies never mix by accident).
  Pipeline(const studyfile::StudyFile& file, exec::StudyInputs setup, storage::Storage& storage,
           exec::RunExecutor& executor, std::ostream& log, bool resume);

  storage::StudyId study_id() const { return study_; }
  // Every step in file order, or only the step named `only` (its earlier steps must be done).
  void run(const std::string& only = "");
  // True when a step's answer is that its config fails (an ablation whose target config
  // failed every run): the verb then exits 1, as `run` does when no run succeeded.
  bool found_failing_config() const { return target_config_failed_; }

 private:
  void run_baseline(const studyfile::BaselineStep& step);
  void run_sensitivity(const studyfile::SensitivityStep& step);
  void run_train(const studyfile::TrainStep& step);
  void run_select(const studyfile::SelectStep& step);
  void run_validate(const studyfile::ValidateStep& step);
  // What the race decided, said and stored as the step's summary.
  void finish_race(const studyfile::ValidateStep& step, const ValidationResult& result);
  void finish_trade_off_race(const studyfile::ValidateStep& step, const ValidationResult& result);
  void run_ablation(const studyfile::AblationStep& step);
  void run_test(const studyfile::TestStep& step);

  void execute(const std::string& step);
  void say(const std::string& text) const;
  // Repeats 0..repeats-1 of every sequence with the baseline family's seeds (shared by the
  // baseline and the test steps, so a candidate's run r meets the noise of the default's).
  // Runs repeats [0, repeats) of each trial on each sequence with the baseline family's seeds,
  // in two waves when repeats > 2: the first two, then the rest only where those two were not
  // copies (method/repeat_copies.hpp): a deterministic config's further repeats would be copies
  // of one observation. Logs how many (trial, sequence) pairs were deterministic.
  // Returns the step's summary entry {"deterministic_pairs": copies, "pairs": trials x sequences}.
  nlohmann::json run_repeats(const std::string& step, const std::vector<storage::TrialId>& trials,
                             const std::vector<std::string>& sequences, std::size_t repeats);
  storage::RunSpec run_spec(const std::string& sequence, std::int64_t repeat, std::uint64_t seed,
                            double frames_fraction = 1.0) const;
  bool done(const std::string& step) const;
  void mark_done(const std::string& step, const nlohmann::json& summary);
  // A done train step that stopped at its budget, which the study file has since raised: the
  // step continues (its trials replay, then new ones run). Throws InputError when a later
  // select or test step was stored from the shorter training.
  bool continues_with_raised_budget(const studyfile::TrainStep& step, std::size_t index) const;
  // A stored ablation asked for again with another target, sequences or seeds would print the
  // old answer as the new one: InputError asking for another step name.
  void refuse_changed_ablation(const studyfile::AblationStep& step) const;
  // A validate step added to a study whose later test steps are stored would race candidates
  // those tests did not get: InputError naming the validate step's line.
  void refuse_validate_after_stored_tests(std::size_t index) const;
  SearchSpace train_space(const studyfile::TrainStep& step) const;
  // The slots a train step keeps trials out for, stored when it first starts, and whether the
  // step was started by an older slamtune that asked whole batches (resumed the same way).
  std::pair<std::size_t, bool> train_slots(const studyfile::TrainStep& step);
  // The default's mean ATE on each training sequence (several sequences: the objective is
  // relative to it); empty for one sequence.
  std::vector<double> train_default_means(const studyfile::TrainStep& step) const;
  // `parameter` narrowed to the swept values at which no sensitivity run failed, when the
  // sensitivity step says drop_failing_values (logged); else unchanged.
  Parameter without_failing_values(const Parameter& parameter,
                                   const studyfile::TrainStep& step) const;
  std::vector<SelectedConfig> current_selection() const;
  // What a test step tests: the survivors of the last validate step before it, else the
  // selection.
  std::vector<SelectedConfig> candidates_for_test(const studyfile::TestStep& step) const;

  const studyfile::StudyFile& file_;
  exec::StudyInputs setup_;
  storage::Storage& storage_;
  exec::RunExecutor& executor_;
  std::ostream& log_;
  storage::StudyId study_ = 0;
  bool target_config_failed_ = false;
};

// The parameters the sensitivity step sweeps: its list, or the whole space (plus the placebo).
std::vector<Parameter> sensitivity_parameters(const studyfile::SensitivityStep& step,
                                              const exec::StudyInputs& setup);

}  // namespace slamtune::method
