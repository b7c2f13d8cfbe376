#pragma once
// What a multi-objective study optimises and how it decides (issue 34), read from the study
// file with every error located at its line:
//   objectives: [{metric: ate_rmse, align: se3}, {metric: cpu_seconds_per_frame},
//                {metric: failure_rate, at_most: 0.05}]
//   - validate: {..., margin: 10%, prefer: speed}
// Metrics: ate_rmse (metres, with align se3 | sim3), cpu_seconds_per_frame,
// wall_seconds_per_frame, peak_memory_mb, failure_rate (a constraint only). Each objective is
// lower-is-better unless it says `better: higher`; `at_most: X` makes an entry a constraint
// (a config whose value exceeds X is infeasible, by how much) instead of an objective.
// Refused, naming the line: a metric twice among the objectives, an unknown metric, a failure
// rate without at_most, an align on a metric other than ate_rmse, a margin outside (0, 100 %),
// and prefer: speed without a speed objective (prefer: accuracy without ate_rmse likewise).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace slamtune::studyfile {

enum class ObjectiveMetric {
  ate_rmse,
  cpu_seconds_per_frame,
  wall_seconds_per_frame,
  peak_memory_mb,
  failure_rate,
};
std::string to_string(ObjectiveMetric metric);
std::optional<ObjectiveMetric> objective_metric_from_string(const std::string& text);
// A metric of speed (CPU or wall seconds per frame), what prefer: speed trades for.
bool is_speed_metric(ObjectiveMetric metric);
struct ObjectiveSpec {
  ObjectiveMetric metric = ObjectiveMetric::ate_rmse;
  std::string align = "se3";      // ate_rmse only
  bool lower_is_better = true;    // better: lower (default) | higher
  std::optional<double> at_most;  // set: a constraint, not an objective
  std::size_t line = 0;
};

struct StudyObjectives {
  std::vector<ObjectiveSpec> objectives;   // in the file's order, each metric once
  std::vector<ObjectiveSpec> constraints;  // the entries with at_most
  bool has(ObjectiveMetric metric) const;
  // The speed objective accuracy may be traded for (the first CPU or wall seconds per frame
  // among the objectives; a constraint does not count): what makes the validate step a
  // trade-off race. nullopt when the study has none.
  std::optional<ObjectiveMetric> speed_objective() const;
};

// The `objectives:` list; throws InputError (source:line) for the bad input above, or for an
// empty list or one whose entries are not mappings.
StudyObjectives read_study_objectives(const YAML::Node& node, const std::string& source);

// A margin written as a percentage ("10%") or a fraction (0.1); must be in (0, 100 %).
double read_margin(const YAML::Node& node, const std::string& source);

enum class Prefer { accuracy, speed, balanced };
std::string to_string(Prefer prefer);
std::optional<Prefer> prefer_from_string(const std::string& text);
// `prefer:` checked against the study's objectives (speed needs a speed objective, accuracy
// ate_rmse); `what` names where it came from in the message ("prefer" or "--prefer").
Prefer read_prefer(const YAML::Node& node, const std::string& source,
                   const StudyObjectives& objectives);
// The same check for a value given on the command line; returns the message, empty when fine.
std::string prefer_problem(Prefer prefer, const StudyObjectives& objectives);

}  // namespace slamtune::studyfile
