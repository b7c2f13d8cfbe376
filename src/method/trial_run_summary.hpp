#pragma once
// What a training trial's runs came to. The pipeline stores it with the trial when it tells the
// optimiser (attribute kRunsSummaryAttribute), so readers of a step of a million trials (export,
// report, status pages) read the trials only, not their runs (bench/read_scale.sh). A trial
// stored without one (an older study, or one still running) is summarised from its runs by the
// same builder, so both read the same.

#include <cstddef>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "storage/storage.hpp"

namespace slamtune::method {

inline constexpr const char* kRunsSummaryAttribute = "runs_summary";

// A run that says something about its config: finished with a result. An interrupted run is
// waiting to run again.
bool run_counts(const storage::RunRecord& run);

struct TrialRunSummary {
  std::size_t runs = 0;      // counting runs (run_counts)
  double run_seconds = 0.0;  // their wall times
  double started_at = 0.0;   // earliest start of any of the trial's runs; 0: none started
  double finished_at = 0.0;  // latest end of a counting run
  // Mean ATE per sequence; nullopt when a run there failed or none counts yet.
  std::map<std::string, std::optional<double>> sequence_means;
  std::string failure;  // the first failed run, "crashed on seq: cause"; "" when none failed
  // What the counting runs cost (issue 34: a study may trade accuracy for speed): CPU seconds
  // and frames summed, and the largest peak resident memory. 0 in a summary stored before.
  double cpu_seconds = 0.0;
  std::int64_t frames = 0;
  std::int64_t peak_rss_kb = 0;
  // CPU seconds per frame over the counting runs; nullopt without frames.
  std::optional<double> cpu_seconds_per_frame() const {
    if (frames <= 0) return std::nullopt;
    return cpu_seconds / static_cast<double>(frames);
  }
};

// Adds runs one at a time (in id order, as storage returns them), so a whole step can be
// summarised while its runs stream past.
class TrialRunSummaryBuilder {
 public:
  void add(const storage::RunRecord& run);
  // A mean (or nullopt) for each of `sequences`, the step's training sequences.
  TrialRunSummary finish(const std::vector<std::string>& sequences) const;

 private:
  TrialRunSummary summary_;
  std::map<std::string, std::pair<double, std::size_t>> sums_;  // sequence -> sum, count
  std::map<std::string, bool> failed_;
};

nlohmann::json summary_json(const TrialRunSummary& summary);

}  // namespace slamtune::method
