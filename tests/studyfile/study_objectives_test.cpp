// The objectives, margin and prefer of a multi-objective study (issue 34): what is read, and
// every refusal naming its line.
#include "studyfile/study_objectives.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "core/input_error.hpp"

namespace slamtune::studyfile {
namespace {

using ::testing::HasSubstr;

StudyObjectives objectives_of(const std::string& yaml) {
  return read_study_objectives(YAML::Load(yaml)["objectives"], "study.yaml");
}

// The message of the InputError `f` throws ("" when it throws none).
template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

TEST(StudyObjectives, ReadsObjectivesAndConstraints) {
  const auto o = objectives_of(R"(
objectives:
  - {metric: ate_rmse, align: sim3}
  - {metric: cpu_seconds_per_frame}
  - {metric: peak_memory_mb, better: lower}
  - {metric: failure_rate, at_most: 0.05}
  - {metric: cpu_seconds_per_frame, at_most: 0.1}
)");
  ASSERT_EQ(o.objectives.size(), 3u);
  EXPECT_EQ(o.objectives[0].metric, ObjectiveMetric::ate_rmse);
  EXPECT_EQ(o.objectives[0].align, "sim3");
  EXPECT_EQ(o.objectives[0].line, 3u);
  EXPECT_EQ(o.objectives[1].metric, ObjectiveMetric::cpu_seconds_per_frame);
  EXPECT_TRUE(o.objectives[2].lower_is_better);
  ASSERT_EQ(o.constraints.size(), 2u);
  EXPECT_EQ(o.constraints[0].metric, ObjectiveMetric::failure_rate);
  EXPECT_DOUBLE_EQ(*o.constraints[0].at_most, 0.05);
  // An objective may also be bounded: the constraint is not a second objective.
  EXPECT_EQ(o.constraints[1].metric, ObjectiveMetric::cpu_seconds_per_frame);
  EXPECT_TRUE(o.has(ObjectiveMetric::ate_rmse));
  EXPECT_FALSE(o.has(ObjectiveMetric::wall_seconds_per_frame));
}

TEST(StudyObjectives, RefusesBadObjectivesNamingTheLine) {
  EXPECT_THAT(error_of([] {
                objectives_of("objectives:\n  - {metric: ate_rmse}\n  - {metric: ate_rmse}\n");
              }),
              HasSubstr("study.yaml:3: the objective ate_rmse is listed twice"));
  EXPECT_THAT(error_of([] { objectives_of("objectives:\n  - {metric: fps}\n"); }),
              HasSubstr("study.yaml:2: unknown metric 'fps' (known: ate_rmse"));
  EXPECT_THAT(error_of([] { objectives_of("objectives:\n  - {metric: failure_rate}\n"); }),
              HasSubstr("study.yaml:2: failure_rate is a constraint"));
  EXPECT_THAT(error_of([] {
                objectives_of("objectives:\n  - {metric: cpu_seconds_per_frame, align: se3}\n");
              }),
              HasSubstr("study.yaml:2: align: only for ate_rmse"));
  EXPECT_THAT(error_of([] { objectives_of("objectives:\n  - {metric: ate_rmse, weight: 2}\n"); }),
              HasSubstr("study.yaml:2: unknown key 'weight'"));
  EXPECT_THAT(
      error_of([] { objectives_of("objectives:\n  - {metric: failure_rate, at_most: 2}\n"); }),
      HasSubstr("in [0, 1]"));
  EXPECT_THAT(error_of([] { objectives_of("objectives:\n  - {metric: ate_rmse, at_most: -1}\n"); }),
              HasSubstr("at_most must be a number >= 0"));
  EXPECT_THAT(
      error_of([] { objectives_of("objectives:\n  - {metric: failure_rate, at_most: 0.1}\n"); }),
      HasSubstr("only constraints"));
  EXPECT_THAT(error_of([] { objectives_of("objectives: []\n"); }),
              HasSubstr("must be a list of {metric: ...}"));
  EXPECT_THAT(error_of([] { objectives_of("objectives:\n  - ate_rmse\n"); }),
              HasSubstr("study.yaml:2: each objective must be a mapping"));
}

TEST(StudyObjectives, MarginAsAPercentageOrAFraction) {
  EXPECT_DOUBLE_EQ(read_margin(YAML::Load("10%"), "s.yaml"), 0.10);
  EXPECT_DOUBLE_EQ(read_margin(YAML::Load("0.05"), "s.yaml"), 0.05);
  for (const char* bad : {"0%", "100%", "0", "1", "150%", "-5%", "ten", "nan"}) {
    EXPECT_THAT(error_of([&] { read_margin(YAML::Load(bad), "s.yaml"); }),
                HasSubstr("margin must be in (0, 100 %)"))
        << bad;
  }
}

TEST(StudyObjectives, PreferNeedsWhatItPrefers) {
  const auto accuracy_only = objectives_of("objectives:\n  - {metric: ate_rmse}\n");
  const auto both =
      objectives_of("objectives:\n  - {metric: ate_rmse}\n  - {metric: wall_seconds_per_frame}\n");
  EXPECT_EQ(read_prefer(YAML::Load("speed"), "s.yaml", both), Prefer::speed);
  EXPECT_EQ(read_prefer(YAML::Load("balanced"), "s.yaml", both), Prefer::balanced);
  EXPECT_EQ(read_prefer(YAML::Load("accuracy"), "s.yaml", accuracy_only), Prefer::accuracy);
  EXPECT_THAT(error_of([&] { read_prefer(YAML::Load("speed"), "s.yaml", accuracy_only); }),
              HasSubstr("s.yaml:1: prefer: speed needs a speed objective"));
  EXPECT_THAT(error_of([&] { read_prefer(YAML::Load("fast"), "s.yaml", both); }),
              HasSubstr("prefer: accuracy, speed or balanced"));
  const auto speed_only = objectives_of("objectives:\n  - {metric: cpu_seconds_per_frame}\n");
  EXPECT_THAT(prefer_problem(Prefer::accuracy, speed_only), HasSubstr("needs ate_rmse"));
  EXPECT_EQ(prefer_problem(Prefer::speed, speed_only), "");
}

}  // namespace
}  // namespace slamtune::studyfile
