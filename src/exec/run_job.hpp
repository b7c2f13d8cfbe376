#pragma once
// One config of one target on one sequence, run N times (what `slamtune run` does): a study
// with one trial, N repeats with distinct recorded seeds, drained by the Executor, summarised
// with the ATE statistics over the successful runs and the count of each outcome.

#include <cstdint>
#include <filesystem>

#include <optional>
#include <string>
#include <vector>
#include "core/statistics.hpp"

#include "core/parameter_listing.hpp"
#include "dataset/stereo_sequence.hpp"
#include "exec/executor.hpp"
#include "exec/run_statistics.hpp"
#include "traj/association.hpp"

namespace slamtune::exec {

struct RunJobOptions {
  std::filesystem::path target_file;
  std::filesystem::path sequence;
  std::string frames;  // "A:B" (half-open), "" = all
  // ASL sequences: the rectification's alpha, and how the stamped ground truth is associated
  // with the frames (a study file's rectify_alpha and ground_truth: {offset, max_diff}).
  dataset::SequenceOptions sequence_options;
  traj::AssociationOptions ground_truth_association;
  std::vector<std::string> assignments;  // "key=value", typed by the target's listing
  std::int64_t repeats = 1;
  // The ATE interval: log-t by default (positive, fits few skewed runs); t is the thesis's.
  IntervalKind interval = IntervalKind::log_t;
  std::uint64_t seed = 1;  // repeat i runs with derive_seed(seed, i)
  std::string storage = "sqlite::memory:";
  std::string study = "run";
  bool resume = false;  // continue runs already in the study (else they are an error)
  std::size_t jobs = 0;
  std::filesystem::path work_root;  // default: beside the database, or a temporary folder
  std::string alignment = "se3";
  ProgressMode progress = ProgressMode::automatic;
};

struct RunJobResult {
  storage::StudyInfo study;
  storage::TrialRecord trial;
  target::SequenceRef sequence;
  std::string target_kind;
  std::filesystem::path work_root;
  // The workdirs went to a temporary folder (the storage is in memory): removed after the runs
  // unless a run failed, whose logs the summary then points to.
  bool work_root_is_temporary = false;
  ExecutorReport report;
  std::vector<storage::RunRecord> runs;  // of this trial, in repeat order
  RunStatistics statistics;
};

// Throws InputError for unusable input (target file, sequence, --set, storage).
RunJobResult run_job(const RunJobOptions& options);

// "name=value" typed by the listing's type for `name` when known (int, float, bool,
// categorical), else inferred (integer, number, true/false, text). InputError naming `option`.
std::pair<std::string, ParamValue> parse_assignment(const std::string& text,
                                                    const std::optional<ParameterListing>& listing,
                                                    const std::string& option = "--set");

nlohmann::json to_json(const RunJobResult& result);
// The human-readable summary printed by `slamtune run`.
std::string format_summary(const RunJobResult& result);

}  // namespace slamtune::exec
