#include "method/trial_run_summary.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace slamtune::method {

bool run_counts(const storage::RunRecord& run) {
  return run.state == storage::RunState::finished && run.result &&
         run.result->outcome != target::Outcome::interrupted;
}

void TrialRunSummaryBuilder::add(const storage::RunRecord& run) {
  if (run.started_at > 0) {
    summary_.started_at =
        summary_.started_at > 0 ? std::min(summary_.started_at, run.started_at) : run.started_at;
  }
  if (!run_counts(run)) return;
  ++summary_.runs;
  summary_.run_seconds += run.result->wall_seconds;
  summary_.cpu_seconds += run.result->cpu_seconds;
  summary_.frames += std::max<std::int64_t>(run.spec.end_frame - run.spec.first_frame, 0);
  summary_.peak_rss_kb = std::max(summary_.peak_rss_kb, run.result->peak_rss_kb);
  summary_.finished_at = std::max(summary_.finished_at, run.finished_at);
  if (const auto ate = run.result->ate_rmse()) {
    auto& [sum, count] = sums_[run.spec.sequence];
    sum += *ate;
    ++count;
  } else {
    failed_[run.spec.sequence] = true;
    if (summary_.failure.empty()) {
      summary_.failure = fmt::format("{} on {}: {}", target::to_string(run.result->outcome),
                                     run.spec.sequence, run.result->cause);
    }
  }
}

TrialRunSummary TrialRunSummaryBuilder::finish(const std::vector<std::string>& sequences) const {
  TrialRunSummary out = summary_;
  for (const auto& sequence : sequences) {
    const auto sum = sums_.find(sequence);
    const auto failed = failed_.find(sequence);
    if (sum == sums_.end() || (failed != failed_.end() && failed->second)) {
      out.sequence_means[sequence] = std::nullopt;
    } else {
      out.sequence_means[sequence] = sum->second.first / static_cast<double>(sum->second.second);
    }
  }
  return out;
}

nlohmann::json summary_json(const TrialRunSummary& summary) {
  nlohmann::json means = nlohmann::json::object();
  for (const auto& [sequence, mean] : summary.sequence_means) {
    means[sequence] = mean ? nlohmann::json(*mean) : nlohmann::json(nullptr);
  }
  return {{"runs", summary.runs},
          {"run_seconds", summary.run_seconds},
          {"started_at", summary.started_at},
          {"finished_at", summary.finished_at},
          {"sequence_means", means},
          {"failure", summary.failure},
          {"cpu_seconds", summary.cpu_seconds},
          {"frames", summary.frames},
          {"peak_rss_kb", summary.peak_rss_kb}};
}

}  // namespace slamtune::method
