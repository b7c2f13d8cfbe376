#include "studyfile/study_objectives.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <set>

#include "core/input_error.hpp"
#include "core/parse_number.hpp"

namespace slamtune::studyfile {
namespace {

std::size_t line_of(const YAML::Node& node) {
  return node.Mark().line >= 0 ? static_cast<std::size_t>(node.Mark().line) + 1 : 0;
}

[[noreturn]] void fail(const std::string& source, const YAML::Node& node,
                       const std::string& message) {
  throw InputError(source, line_of(node), message);
}

const char* const kMetricList =
    "ate_rmse, cpu_seconds_per_frame, wall_seconds_per_frame, peak_memory_mb, failure_rate";

}  // namespace

std::string to_string(ObjectiveMetric metric) {
  switch (metric) {
    case ObjectiveMetric::ate_rmse:
      return "ate_rmse";
    case ObjectiveMetric::cpu_seconds_per_frame:
      return "cpu_seconds_per_frame";
    case ObjectiveMetric::wall_seconds_per_frame:
      return "wall_seconds_per_frame";
    case ObjectiveMetric::peak_memory_mb:
      return "peak_memory_mb";
    case ObjectiveMetric::failure_rate:
      return "failure_rate";
  }
  return "?";
}

std::optional<ObjectiveMetric> objective_metric_from_string(const std::string& text) {
  for (const auto m : {ObjectiveMetric::ate_rmse, ObjectiveMetric::cpu_seconds_per_frame,
                       ObjectiveMetric::wall_seconds_per_frame, ObjectiveMetric::peak_memory_mb,
                       ObjectiveMetric::failure_rate}) {
    if (to_string(m) == text) return m;
  }
  return std::nullopt;
}

bool is_speed_metric(ObjectiveMetric metric) {
  return metric == ObjectiveMetric::cpu_seconds_per_frame ||
         metric == ObjectiveMetric::wall_seconds_per_frame;
}

bool StudyObjectives::has(ObjectiveMetric metric) const {
  for (const auto& o : objectives) {
    if (o.metric == metric) return true;
  }
  return false;
}

std::optional<ObjectiveMetric> StudyObjectives::speed_objective() const {
  for (const auto& o : objectives) {
    if (is_speed_metric(o.metric) && o.lower_is_better) return o.metric;
  }
  return std::nullopt;
}

StudyObjectives read_study_objectives(const YAML::Node& node, const std::string& source) {
  if (!node.IsSequence() || node.size() == 0) {
    fail(source, node,
         "'objectives' must be a list of {metric: ...}, e.g. objectives: [{metric: ate_rmse}, "
         "{metric: cpu_seconds_per_frame}]");
  }
  StudyObjectives out;
  std::set<ObjectiveMetric> seen;
  for (const auto& entry : node) {
    if (!entry.IsMap() || !entry["metric"]) {
      fail(source, entry,
           "each objective must be a mapping with a metric, e.g. {metric: ate_rmse}");
    }
    for (const auto& kv : entry) {
      const auto key = kv.first.IsScalar() ? kv.first.Scalar() : std::string();
      if (key != "metric" && key != "align" && key != "better" && key != "at_most") {
        fail(source, kv.first,
             fmt::format("unknown key '{}' in an objective (allowed: align, at_most, better, "
                         "metric)",
                         key));
      }
    }
    ObjectiveSpec spec;
    spec.line = line_of(entry);
    const auto metric_node = entry["metric"];
    const auto metric =
        metric_node.IsScalar() ? objective_metric_from_string(metric_node.Scalar()) : std::nullopt;
    if (!metric) {
      fail(
          source, metric_node,
          fmt::format("unknown metric '{}' (known: {})",
                      metric_node.IsScalar() ? metric_node.Scalar() : "a non-scalar", kMetricList));
    }
    spec.metric = *metric;
    if (const auto align = entry["align"]) {
      if (spec.metric != ObjectiveMetric::ate_rmse) {
        fail(source, align,
             fmt::format("align: only for ate_rmse, not {}", to_string(spec.metric)));
      }
      if (!align.IsScalar() || (align.Scalar() != "se3" && align.Scalar() != "sim3")) {
        fail(source, align, "align: use se3 (stereo, metric scale) or sim3 (monocular)");
      }
      spec.align = align.Scalar();
    }
    if (const auto better = entry["better"]) {
      if (!better.IsScalar() || (better.Scalar() != "lower" && better.Scalar() != "higher")) {
        fail(source, better, "better: lower or higher");
      }
      spec.lower_is_better = better.Scalar() == "lower";
    }
    if (const auto at_most = entry["at_most"]) {
      const auto value = at_most.IsScalar() ? parse_finite_double(at_most.Scalar()) : std::nullopt;
      if (!value || *value < 0.0) fail(source, at_most, "at_most must be a number >= 0");
      if (spec.metric == ObjectiveMetric::failure_rate && *value > 1.0) {
        fail(source, at_most, "at_most of failure_rate is a fraction of runs, in [0, 1]");
      }
      spec.at_most = *value;
      out.constraints.push_back(spec);
      continue;
    }
    if (spec.metric == ObjectiveMetric::failure_rate) {
      fail(source, entry,
           "failure_rate is a constraint, not an objective: give it a bound, e.g. "
           "{metric: failure_rate, at_most: 0.05}");
    }
    if (!seen.insert(spec.metric).second) {
      fail(source, metric_node,
           fmt::format("the objective {} is listed twice; each metric once",
                       to_string(spec.metric)));
    }
    out.objectives.push_back(spec);
  }
  if (out.objectives.empty()) {
    fail(source, node, "'objectives' has only constraints (at_most): name at least one objective");
  }
  return out;
}

double read_margin(const YAML::Node& node, const std::string& source) {
  std::optional<double> value;
  if (node.IsScalar()) {
    std::string text = node.Scalar();
    const bool percent = !text.empty() && text.back() == '%';
    if (percent) text.pop_back();
    value = parse_finite_double(text);
    if (value && percent) *value /= 100.0;
  }
  if (!value || !(*value > 0.0 && *value < 1.0)) {
    fail(source, node,
         fmt::format("margin must be in (0, 100 %), as a percentage (margin: 10%) or a fraction "
                     "(margin: 0.1); got '{}'",
                     node.IsScalar() ? node.Scalar() : "a non-scalar"));
  }
  return *value;
}

std::string to_string(Prefer prefer) {
  switch (prefer) {
    case Prefer::accuracy:
      return "accuracy";
    case Prefer::speed:
      return "speed";
    case Prefer::balanced:
      return "balanced";
  }
  return "?";
}

std::optional<Prefer> prefer_from_string(const std::string& text) {
  for (const auto p : {Prefer::accuracy, Prefer::speed, Prefer::balanced}) {
    if (to_string(p) == text) return p;
  }
  return std::nullopt;
}

std::string prefer_problem(Prefer prefer, const StudyObjectives& objectives) {
  const bool speed = objectives.has(ObjectiveMetric::cpu_seconds_per_frame) ||
                     objectives.has(ObjectiveMetric::wall_seconds_per_frame);
  if (prefer != Prefer::accuracy && !speed) {
    return fmt::format(
        "prefer: {} needs a speed objective (cpu_seconds_per_frame or wall_seconds_per_frame) "
        "in 'objectives'",
        to_string(prefer));
  }
  if (prefer != Prefer::speed && !objectives.has(ObjectiveMetric::ate_rmse)) {
    return fmt::format("prefer: {} needs ate_rmse in 'objectives'", to_string(prefer));
  }
  return {};
}

Prefer read_prefer(const YAML::Node& node, const std::string& source,
                   const StudyObjectives& objectives) {
  const auto prefer = node.IsScalar() ? prefer_from_string(node.Scalar()) : std::nullopt;
  if (!prefer) fail(source, node, "prefer: accuracy, speed or balanced");
  if (const auto problem = prefer_problem(*prefer, objectives); !problem.empty()) {
    fail(source, node, problem);
  }
  return *prefer;
}

}  // namespace slamtune::studyfile
