#include "method/objective_values.hpp"

#include <fmt/format.h>

#include <map>

#include "method/non_dominated_selection.hpp"

namespace slamtune::method {

std::optional<double> run_metric(ObjectiveMetric metric, const storage::RunSpec& spec,
                                 const storage::RunResultRecord& result) {
  const auto frames = static_cast<double>(spec.end_frame - spec.first_frame);
  switch (metric) {
    case ObjectiveMetric::ate_rmse:
      return result.ate_rmse();
    case ObjectiveMetric::cpu_seconds_per_frame:
      if (frames <= 0.0) return std::nullopt;
      return result.cpu_seconds / frames;
    case ObjectiveMetric::wall_seconds_per_frame:
      if (frames <= 0.0) return std::nullopt;
      return result.wall_seconds / frames;
    case ObjectiveMetric::peak_memory_mb:
      return static_cast<double>(result.peak_rss_kb) / 1024.0;
    case ObjectiveMetric::failure_rate:
      return std::nullopt;
  }
  return std::nullopt;
}

std::optional<TrialObjectives> trial_objectives(const StudyObjectives& objectives, double accuracy,
                                                const TrialRunSummary& summary,
                                                std::string& missing) {
  std::map<ObjectiveMetric, double> known = {{ObjectiveMetric::ate_rmse, accuracy},
                                             {ObjectiveMetric::failure_rate, 0.0}};
  if (summary.frames > 0) {
    const auto frames = static_cast<double>(summary.frames);
    known[ObjectiveMetric::cpu_seconds_per_frame] = summary.cpu_seconds / frames;
    known[ObjectiveMetric::wall_seconds_per_frame] = summary.run_seconds / frames;
  }
  known[ObjectiveMetric::peak_memory_mb] = static_cast<double>(summary.peak_rss_kb) / 1024.0;
  TrialObjectives out;
  for (const auto& o : objectives.objectives) {
    const auto it = known.find(o.metric);
    if (it == known.end()) {
      missing = fmt::format("{} is unknown: its runs had no frames", to_string(o.metric));
      return std::nullopt;
    }
    out.values.push_back(o.lower_is_better ? it->second : -it->second);
  }
  out.violation = constraint_violation(objectives.constraints, known);
  return out;
}

}  // namespace slamtune::method
