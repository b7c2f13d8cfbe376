#pragma once
// Reads a training trial's stored row (storage::StoredTrial) into its view: the config, the
// optimiser's attributes and, when the pipeline stored one, the runs' summary. With simdjson's
// on-demand parser, not nlohmann's DOM: a step of a million trials parses in about 0.2 s
// instead of 3.6 s (two small documents per trial; measured in bench/read_scale.sh).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "method/study_results.hpp"
#include "method/trial_run_summary.hpp"
#include "storage/storage.hpp"

namespace slamtune::method {

struct ReadTrainTrial {
  TrainTrialView view;  // runs, times, means and failure filled in from `summary`
  std::optional<TrialRunSummary> summary;  // nullopt: stored without one (read its runs)
};

class TrainTrialReader {
 public:
  TrainTrialReader();
  ~TrainTrialReader();
  TrainTrialReader(const TrainTrialReader&) = delete;
  TrainTrialReader& operator=(const TrainTrialReader&) = delete;

  // Throws std::invalid_argument naming the trial when its JSON is not what slamtune writes.
  ReadTrainTrial read(const storage::StoredTrial& row);

 private:
  struct Parser;
  std::unique_ptr<Parser> parser_;
};

// The view's run fields from a summary, and its mean on each of `sequences` (or nullopt) into
// means[0 .. sequences.size()), the trial's row of TrainResult::sequence_means.
void apply_summary(TrainTrialView& view, TrialRunSummary&& summary,
                   const std::vector<std::string>& sequences, std::optional<double>* means);

}  // namespace slamtune::method
