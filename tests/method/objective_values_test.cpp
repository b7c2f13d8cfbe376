// A run's and a training trial's values of a study's metrics (issue 34).
#include "method/objective_values.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

namespace slamtune::method {
namespace {

TEST(StudyObjectives, RunMetricsPerFrame) {
  storage::RunSpec spec;
  spec.first_frame = 100;
  spec.end_frame = 300;
  storage::RunResultRecord result;
  result.outcome = target::Outcome::ok;
  result.metrics = {{"ate_rmse", 0.5}};
  result.cpu_seconds = 4.0;
  result.wall_seconds = 2.0;
  result.peak_rss_kb = 2048;
  EXPECT_DOUBLE_EQ(*run_metric(ObjectiveMetric::ate_rmse, spec, result), 0.5);
  EXPECT_DOUBLE_EQ(*run_metric(ObjectiveMetric::cpu_seconds_per_frame, spec, result), 0.02);
  EXPECT_DOUBLE_EQ(*run_metric(ObjectiveMetric::wall_seconds_per_frame, spec, result), 0.01);
  EXPECT_DOUBLE_EQ(*run_metric(ObjectiveMetric::peak_memory_mb, spec, result), 2.0);
  EXPECT_FALSE(run_metric(ObjectiveMetric::failure_rate, spec, result));
  spec.end_frame = spec.first_frame;
  EXPECT_FALSE(run_metric(ObjectiveMetric::cpu_seconds_per_frame, spec, result));
}

TEST(StudyObjectives, TrialObjectivesInTheFilesOrderWithTheViolation) {
  const auto objectives = studyfile::read_study_objectives(
      YAML::Load("[{metric: cpu_seconds_per_frame}, {metric: ate_rmse}, {metric: peak_memory_mb, "
                 "better: higher}, {metric: wall_seconds_per_frame, at_most: 0.01}]"),
      "s.yaml");
  TrialRunSummary summary;
  summary.frames = 200;
  summary.cpu_seconds = 4.0;
  summary.run_seconds = 3.0;
  summary.peak_rss_kb = 2048;
  std::string missing;
  const auto values = trial_objectives(objectives, 0.9, summary, missing);
  ASSERT_TRUE(values);
  EXPECT_EQ(values->values, (std::vector<double>{0.02, 0.9, -2.0}));
  // Wall 0.015 s per frame against at most 0.01: 50 % over.
  EXPECT_DOUBLE_EQ(values->violation, 0.5);
  summary.frames = 0;
  EXPECT_FALSE(trial_objectives(objectives, 0.9, summary, missing));
  EXPECT_NE(missing.find("cpu_seconds_per_frame is unknown"), std::string::npos);
}

}  // namespace
}  // namespace slamtune::method
