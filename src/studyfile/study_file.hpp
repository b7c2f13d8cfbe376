#pragma once
// A study file: the whole thesis pipeline in one YAML document, read and checked before any run
// starts. Everything that can be wrong with it without running the target (unknown keys, empty
// test sets, zero budgets, steps naming undefined sequences) is an InputError naming the file,
// the line and the key; what needs the target (its parameters) or the data (ground truth) is
// checked by the pipeline's prepare step, still before the first run.
//
//   study: main-job                      # name; storage keys everything by it
//   storage: sqlite:main-job.db          # default: sqlite:<study>.db beside the study file
//   seed: 1                              # every run's seed derives from it
//   workers: 2                           # runs at once
//   target: {kind: stvo, timeout: 120s}  # a target description inline, or a path to one
//   sequences:
//     train: {path: data/train, frames: "0:120"}
//     test-a: {path: data/test-a}
//   space: {stvo.fast.threshold: {rule: thesis}, ...}   # core/search_space.hpp
//   objective: {metric: ate_rmse, align: se3}           # align: se3 | sim3
//   steps:
//     - baseline: {sequences: [train, test-a], repeats: 100, interval: t}
//     - sensitivity: {sequence: train, repeats: 5, top: 3, placebo: stvo.placebo}
//     - train: {name: ga, sequences: [train], optimizer: {kind: ga, population: 20},
//               budget: {runs: 400, time: 10m}}
//     - select: {top: 5}
//     - test: {sequences: [test-a], repeats: 1}

#include <yaml-cpp/yaml.h>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/config.hpp"
#include "core/statistics.hpp"
#include "studyfile/study_objectives.hpp"

namespace slamtune::studyfile {

struct SequenceEntry {
  std::string name;
  std::filesystem::path path;  // absolute (relative paths resolve against the study file)
  std::string frames;          // "A:B" or "" for the whole sequence
  std::size_t line = 0;
  // ASL (EuRoC/TUM-VI) sequences only; a study refuses them on any other sequence when it opens
  // it (studyfile/study_sequence.hpp), since the layout is only known from the folder.
  double rectify_alpha = 0.0;           // how much of the distorted images rectification keeps
  double ground_truth_offset = 0.0;     // seconds added to the frames' stamps
  double ground_truth_max_diff = 0.01;  // seconds; evo's default
  std::size_t rectify_alpha_line = 0;   // the keys' lines, 0 when not given
  std::size_t ground_truth_line = 0;
};

struct BaselineStep {
  std::vector<std::string> sequences;
  std::size_t repeats = 100;
  IntervalKind interval = IntervalKind::student_t;
  double level = 0.95;
};

struct SensitivityStep {
  std::string sequence;
  std::size_t repeats = 5;
  std::vector<std::string> parameters;  // empty: every parameter of the space
  std::string placebo;                  // a parameter the target ignores (control); optional
  std::size_t top = 5;                  // 0: keep all
  double alpha = 0.05;
  std::size_t resamples = 2000;
  // Rank by the failure-aware rho (failed runs ranked worst) instead of the thesis's rho on
  // successful runs: a parameter that crashes the SLAM at some values comes out sensitive.
  bool rank_by_failure_aware = false;
  // Narrow the train step's space to the swept values at which no run failed (logged).
  bool drop_failing_values = false;
};

struct Budget {
  std::optional<std::size_t> runs;  // target runs of this step
  std::optional<double> seconds;    // run time of this step (rule: sum of run wall times /
                                    // workers, so a resumed step is charged what it used)
  // Whether a step that used `used_runs` runs and `used_seconds` of run time must stop.
  bool spent(std::size_t used_runs, double used_seconds) const {
    return (runs && used_runs >= *runs) || (seconds && used_seconds >= *seconds);
  }
};

struct TrainStep {
  std::string name = "train";
  std::vector<std::string> sequences;
  YAML::Node optimizer;  // handed to the optimiser factory
  Budget budget;
  std::size_t repeats = 1;  // runs averaged per trial at full fidelity
  // Which parameters are tuned: "sensitivity" (the top k of the sensitivity step, the default
  // when there is one), "space" (all of the space) or an explicit list.
  std::vector<std::string> parameters;
  bool parameters_from_sensitivity = true;
  std::size_t line = 0;
};

// What select does when no trained config passes eq. 4.1 (a short training budget often finds
// none): `none` tests nothing and says so; `best` tests the best trained configs anyway, marked
// as not having passed, so the test step still shows how far they are from the default.
enum class SelectFallback { none, best };

struct SelectStep {
  std::size_t top = 0;            // 0: all that pass eq. 4.1
  std::vector<std::string> from;  // train step names; empty: all
  SelectFallback fallback = SelectFallback::none;
  std::size_t fallback_count = 3;  // with `best` and top 0: how many to test
  // Several objectives: the front only among configs that pass eq. 4.1 (`require_eq_4_1`).
  bool require_eq_4_1 = false;
};

struct TestStep {
  std::string name = "test";
  std::vector<std::string> sequences;
  std::size_t repeats = 1;  // 1: one run each (shortened test); M > 1: means with CIs
  IntervalKind interval = IntervalKind::student_t;
  double level = 0.95;
};

// The race of the selected configs against the default on validation sequences that no tuning
// step used (F-race style): each look runs every candidate still in the race and the default on
// the same seeds, tests each candidate against the default with Wilcoxon's signed-rank test on
// the paired log ratios over sequences x seeds, and adds seeds while a candidate is undecided.
// A candidate survives when it beats the default with Holm's correction over the candidates and
// a Bonferroni split of alpha over the looks, so the chance that any config without a real gain
// survives stays <= alpha however often the race looks.
struct ValidateStep {
  std::string name = "validate";
  std::vector<std::string> sequences;
  std::size_t candidates = 5;    // the best k of the selection enter the race
  std::size_t min_repeats = 2;   // seeds per sequence at the first look
  std::size_t max_repeats = 10;  // seeds per sequence at the last look
  std::size_t repeats_step = 2;  // seeds added per look
  double alpha = 0.05;           // family-wise error over candidates and looks
  bool require_eq_4_1 = true;    // race only configs that passed thesis eq. 4.1
  // A study of several objectives (issue 34): accuracy within this margin of the default's
  // counts as not worse (`margin: 10%`), and which survivor `recommend` names (`prefer:`).
  double margin = kDefaultMargin;
  std::optional<Prefer> prefer;
  std::size_t line = 0;

  // The default margin: what 8-12 validation sequences at 4-12 seeds resolve for a target
  // whose runs vary by about 10 % (tests/method/trade_off_race_test.cpp, docs/usage/method.md).
  static constexpr double kDefaultMargin = 0.10;

  // Seeds per sequence at each look: min, min + step, ..., max.
  std::vector<std::size_t> looks() const;
};

// Which changes from the default to a target config carry the gain (analysis/ablation_path.hpp):
// the greedy ablation path on `sequences` x `repeats` seeds of the ablation family.
struct AblationStep {
  std::string name = "ablation";
  std::vector<std::string> sequences;  // empty: the last validate step's sequences
  std::size_t repeats = 5;
  double alpha = 0.05;
  bool racing = true;          // stop a change early when it is clearly behind the stage's best
  bool to_recommended = true;  // the recommendation's candidate (the race's winner)
  Config to;                   // otherwise this config (values typed by the study's space)
  std::size_t line = 0;
};

using StepSpec = std::variant<BaselineStep, SensitivityStep, TrainStep, SelectStep, TestStep,
                              ValidateStep, AblationStep>;
std::string step_kind(const StepSpec& step);  // "baseline", "sensitivity", ...
std::string step_name(const StepSpec& step);  // kind, or the train/test step's name

struct StudyFile {
  std::filesystem::path path;
  std::string name;
  std::string storage;  // storage URL
  std::uint64_t seed = 1;
  std::size_t workers = 1;
  YAML::Node target;                      // the target description (inline)
  std::filesystem::path target_base_dir;  // where its relative paths resolve
  std::string target_source;              // file named in its errors
  std::vector<SequenceEntry> sequences;
  YAML::Node space;
  std::string align = "se3";
  // `objectives:` (issue 34); nullopt: the one objective, ATE (`objective:`).
  std::optional<StudyObjectives> objectives;
  std::vector<StepSpec> steps;
  std::vector<std::size_t> step_lines;

  const SequenceEntry* find_sequence(const std::string& name) const;
  // The objectives an optimiser of this study is told (1 without `objectives:`).
  std::size_t objective_count() const { return objectives ? objectives->objectives.size() : 1; }
};

// Reads and checks a study file (InputError naming file:line and the key at fault).
StudyFile load_study_file(const std::filesystem::path& path);
StudyFile parse_study_file(const std::string& yaml_text, const std::filesystem::path& path);

// The sensitivity step's placebo (a control, never tuned); "" without one.
std::string placebo_name(const StudyFile& file);

}  // namespace slamtune::studyfile
