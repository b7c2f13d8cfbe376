#pragma once
// What a study has found so far, read back from storage alone (no target, no executor): the
// default's CIs, the parameters' influence, every training trial, the selected configs and the
// test scores. Pipeline steps read earlier steps through it, and exports and the report are
// made from it, so a half-finished study reports what it holds.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/ablation_path.hpp"
#include "analysis/sensitivity_analysis.hpp"
#include "core/config.hpp"
#include "core/search_space.hpp"
#include "core/significance.hpp"
#include "method/default_interval.hpp"
#include "method/objective_values.hpp"
#include "method/rates.hpp"
#include "method/validation_race.hpp"
#include "storage/parallel_trial_reads.hpp"
#include "storage/storage.hpp"
#include "studyfile/study_file.hpp"

namespace slamtune::method {

// One finished run as the report needs it.
struct RunView {
  std::string sequence;
  std::int64_t repeat = 0;
  std::optional<double> ate;  // nullopt: failed
  std::string outcome;        // "ok", "crashed", ...
  std::string cause;
  double wall_seconds = 0.0;
  double finished_at = 0.0;  // unix seconds
  std::string trajectory;    // estimate file of the run (may be gone)
  std::string digest;        // of its trajectory ("" when unknown): equal digests are copies
  double cpu_seconds = 0.0;
  std::int64_t first_frame = 0;
  std::int64_t end_frame = 0;
};

struct BaselineSequence {
  RepeatSummary summary;
  std::vector<double> ates;  // successful runs, for Welch tests and plots
  std::vector<RunView> runs;
  bool deterministic = false;  // its first two repeats were copies (method/repeat_copies.hpp)
};

struct BaselineResult {
  std::map<std::string, BaselineSequence> sequences;
  std::size_t queued = 0;  // runs not finished yet
};

struct SensitivityResult {
  std::string sequence;
  std::vector<analysis::ParameterInfluence> influences;  // ranked by |rho|
  std::vector<std::string> selected;                     // top k, placebo excluded
  std::string placebo;
  std::optional<bool> placebo_significant;  // nullopt when there is no placebo
  std::size_t queued = 0;
};

struct TrainTrialView {
  std::int64_t optimizer_id = 0;
  Config config;
  std::optional<double> objective;  // nullopt: failed or not finished
  bool finished = false;
  std::string failure;
  double frames_fraction = 1.0;
  std::int64_t repeats = 1;
  int group = -1;
  int stage = -1;
  bool confirms = false;  // a confirming re-run of an earlier config (optimizer confirm_runs)
  std::size_t runs = 0;
  double run_seconds = 0.0;  // sum of the trial's run wall times
  double finished_at = 0.0;  // latest run end, unix seconds
  // CPU seconds per frame over its runs (a speed objective); nullopt when unknown.
  std::optional<double> cpu_seconds_per_frame;
  // What its runs cost, summed (the objectives of a multi-objective study are made from these,
  // method/objective_values.hpp): 0 when the trial was stored before they were recorded.
  double cpu_seconds = 0.0;
  std::int64_t frames = 0;
  std::int64_t peak_rss_kb = 0;
  // (Its mean ATE per training sequence is in TrainResult::sequence_means.)
  bool full_fidelity() const { return frames_fraction >= 1.0; }
};

// The optimiser's incumbent (its noise-aware answer: the lowest mean over a config's runs,
// Optimizer::incumbent()) from the moment it changed: the step's anytime curve.
struct IncumbentPoint {
  std::size_t runs = 0;    // training runs spent when it became the incumbent
  std::size_t trials = 0;  // trials told by then
  Config config;
  double mean = 0.0;             // its objective, the mean over its runs
  std::int64_t config_runs = 0;  // as the optimiser counts them (trials x fidelity repeats)
};

struct TrainResult {
  std::string name;
  std::string optimizer;
  std::vector<std::string> sequences;
  std::vector<TrainTrialView> trials;  // in the optimiser's order
  // Each trial's mean ATE on each training sequence at its fidelity (nullopt when a run
  // failed): trial by trial, in `sequences` order. One flat table rather than a map per trial:
  // a step of a million trials saved 100 MB of map nodes. Read it with sequence_mean().
  std::vector<std::optional<double>> sequence_means;
  std::vector<IncumbentPoint> incumbents;  // in order; empty if stored before it was recorded
  // The space the step tuned (after the sensitivity step's top k and dropped values); nullopt
  // for a step stored before the space was recorded.
  std::optional<SearchSpace> space;
  std::size_t runs = 0;
  double run_seconds = 0.0;
  double started_at = 0.0;  // earliest run start, unix seconds
  bool done = false;

  // The mean of trials[trial] on sequences[sequence].
  std::optional<double> sequence_mean(std::size_t trial, std::size_t sequence) const {
    return sequence_means[trial * sequences.size() + sequence];
  }
};

struct SelectedConfig {
  std::string key;  // config_key
  Config config;
  double objective = 0.0;
  std::string from;  // train step
  std::int64_t optimizer_id = 0;
  bool passed = true;  // false: chosen by `fallback: best`, it did not pass eq. 4.1
  // A multi-objective study's selection (the non-dominated set): the config's objective values,
  // minimised, in the file's order, and its constraint violation; empty with one objective.
  std::vector<double> objectives;
  double violation = 0.0;
};

struct TestCandidate {
  SelectedConfig config;
  CandidateScore score;
  // Per test sequence: successful runs, failures, and Welch's p against the default's runs
  // (nullopt when either side has fewer than 2 runs).
  std::vector<std::size_t> runs;
  std::vector<std::size_t> failures;
  std::vector<std::optional<double>> welch_p;
  std::vector<std::vector<RunView>> run_views;
  std::vector<bool> deterministic;  // per test sequence: its first two repeats were copies
};

struct TestResult {
  std::string name;
  std::size_t repeats = 1;
  std::vector<DefaultInterval> references;
  std::vector<TestCandidate> candidates;
  std::size_t queued = 0;
};

struct ValidationCandidate {
  SelectedConfig config;
  storage::TrialId trial = 0;
  bool eligible = true;  // may race (passed eq. 4.1, or the step does not require it)
};

// The progress of either race, as the pipeline drives it: what the next look needs.
struct RaceProgress {
  bool finished = false;
  std::size_t looks_done = 0;
  std::size_t looks_planned = 0;
  std::size_t next_repeats = 0;
  // As RaceOutcome's: index 0 the default, i + 1 candidate i; empty where the race asks no
  // more runs of a config (out of the race, or a trade-off survivor whose claims are shown).
  std::vector<std::vector<std::size_t>> repeats_needed;
};

struct ValidationResult {
  std::string name;
  std::vector<std::string> sequences;
  std::vector<ValidationCandidate> candidates;  // in the selection's order
  // The race of a study with one objective, or of several without a speed objective:
  // race.candidates parallel to candidates. Empty (no candidates) when trade_off is set.
  RaceOutcome race;
  // A study whose objectives include speed (issue 34): the trade-off race ("as accurate within
  // the margin, and faster"), on the speed objective's cost, and the step's preference.
  std::optional<TradeOffOutcome> trade_off;
  std::optional<ObjectiveMetric> speed;
  Prefer prefer = Prefer::balanced;
  RaceProgress progress() const;
  std::optional<storage::TrialId> default_trial;
  std::size_t runs = 0;    // finished runs of the step
  std::size_t queued = 0;  // runs not finished yet
  bool done = false;
  bool started() const { return default_trial.has_value(); }
};

struct AblationResult {
  std::string name;
  std::vector<std::string> sequences;
  std::optional<analysis::AblationPath>
      path;                 // nullopt until the step has chosen its target config
  std::string target_from;  // "recommended ga#12", or "study file"
  bool done = false;
};

struct StudyResults {
  std::string name;
  std::string storage;
  std::optional<BaselineResult> baseline;
  std::optional<SensitivityResult> sensitivity;
  std::vector<TrainResult> trains;
  std::optional<std::vector<SelectedConfig>> selection;
  std::vector<ValidationResult> validations;
  std::vector<TestResult> tests;
  std::vector<AblationResult> ablations;
};

// Trial keys and step names in storage.
std::string incumbents_key(const std::string& train_step);
std::string train_space_key(const std::string& train_step);
// The marker of a finished step (its summary). A marker set to null is cleared: storage has no
// delete for study values.
std::string done_key(const std::string& step);
bool step_done(storage::Storage& storage, storage::StudyId study, const std::string& step);
inline constexpr const char* kBaselineStep = "baseline";
inline constexpr const char* kSensitivityStep = "sensitivity";
inline constexpr const char* kDefaultTrialKey = "default";
std::string train_trial_key(std::int64_t optimizer_id);
std::string sensitivity_trial_key(const std::string& parameter, const ParamValue& value);

// Seeds: every run of repeat r in a step family draws the same seed (common random numbers:
// configs are compared under the same noise). Baseline and test share a family, so a tested
// config meets the default's seeds; training and sensitivity get their own.
std::uint64_t run_seed(std::uint64_t study_seed, const std::string& family, std::int64_t repeat);

// Reads everything the study holds. `file` tells which steps exist and their settings.
StudyResults collect_results(const studyfile::StudyFile& file, storage::Storage& storage);

// Pieces of the above, for steps that need one earlier step.
BaselineResult collect_baseline(const studyfile::StudyFile& file, storage::Storage& storage,
                                storage::StudyId study);
std::optional<SensitivityResult> collect_sensitivity(const studyfile::StudyFile& file,
                                                     storage::Storage& storage,
                                                     storage::StudyId study);
// A big step is read on a thread per core, in parts of at least `min_trials_per_part` trial
// numbers (storage::visit_stored_trials_in_parts); the result is the same for any part size.
TrainResult collect_train(const studyfile::TrainStep& step, storage::Storage& storage,
                          storage::StudyId study,
                          std::int64_t min_trials_per_part = storage::kTrialsPerReadPart);
// Eq. 4.1 over the train steps `step.from` (all when empty): each of the trial's training
// sequences has mean ATE <= l_d there and no run failed; best objective first, top k.
std::vector<SelectedConfig> select_configs(const studyfile::StudyFile& file,
                                           const studyfile::SelectStep& step,
                                           const BaselineResult& baseline,
                                           const std::vector<TrainResult>& trains);
TestResult collect_test(const studyfile::StudyFile& file, const studyfile::TestStep& step,
                        const BaselineResult& baseline,
                        const std::vector<SelectedConfig>& selection, storage::Storage& storage,
                        storage::StudyId study);

RunView run_view(const storage::RunRecord& run);
// A successful run's cost per frame on a speed metric (CPU or wall seconds); nullopt for a
// failed run or one without frames.
std::optional<double> per_frame_cost(const RunView& run, ObjectiveMetric speed);
// The speed objective a study trades accuracy for (its validate step then runs the trade-off
// race); nullopt with one objective or none of speed.
std::optional<ObjectiveMetric> trade_off_speed(const studyfile::StudyFile& file);
// Whether the runs of one config on one sequence hold repeats 0 and 1, both successful, with
// bit-identical trajectories: the config is deterministic there, and its runs are one value.
bool deterministic_runs(const std::vector<RunView>& runs);

// The validate step's race as storage holds it (its entrants are its trials): the trade-off
// race on `speed`'s cost when given (trade_off_speed), else the race on accuracy.
ValidationResult collect_validation(const studyfile::ValidateStep& step, storage::Storage& storage,
                                    storage::StudyId study,
                                    std::optional<ObjectiveMetric> speed = std::nullopt);
// The ablation step's path as storage holds it; the target config is what the step stored
// when it started (ablation_target_key).
std::string ablation_target_key(const std::string& step);
// The sequences an ablation step runs on: its own, else the last validate step's.
std::vector<std::string> ablation_sequences(const studyfile::StudyFile& file,
                                            const studyfile::AblationStep& step);
AblationResult collect_ablation(const studyfile::StudyFile& file,
                                const studyfile::AblationStep& step, storage::Storage& storage,
                                storage::StudyId study);
// The survivors of a race, the winner first, then the others by mean log ratio: what a test
// step after the validate step tests. A trade-off race's survivors are ordered by `prefer`
// (the step's when not given; method/trade_off_recommendation.hpp's pick_trade_off scores).
std::vector<SelectedConfig> survivors(const ValidationResult& validation,
                                      std::optional<Prefer> prefer = std::nullopt);

}  // namespace slamtune::method
