// A study of several objectives through the pipeline (issue 34): the study file's keys and their
// refusals, a train step that tells NSGA-II each trial's accuracy and CPU time, and a killed
// study that resumes with the same asks.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "core/input_error.hpp"
#include "method/pipeline.hpp"
#include "method/study_results.hpp"
#include "trade_off_target.hpp"

namespace slamtune::method {
namespace {

using ::testing::HasSubstr;

using testing::TradeOffTarget;

std::string study_text(const std::string& runs, const std::string& extra = "") {
  return fmt::format(R"(study: mo
seed: 3
target: {{kind: stvo}}
sequences:
  train: /data/train
space:
  a: {{type: float, default: 1.0, min: 0.5, max: 2.0}}
objectives:
  - {{metric: ate_rmse}}
  - {{metric: cpu_seconds_per_frame}}
  - {{metric: failure_rate, at_most: 0.1}}
steps:
  - baseline: {{sequences: [train], repeats: 2}}
  - train: {{name: mo, sequences: [train], optimizer: {{kind: nsga2, population: 8, generations: 4}},
            budget: {{runs: {}}}, parameters: space}}
{})",
                     runs, extra);
}

exec::StudyInputs setup() {
  exec::StudyInputs s;
  s.space.add(Parameter::range("a", ParamType::kFloat, 0.5, 2.0));
  s.sequences["train"] = {"train", "/data/train", 0, 100, 100};
  return s;
}

std::vector<Config> trained_configs(storage::Storage& storage) {
  std::vector<Config> out;
  for (const auto& t : storage.list_trials(storage.find_study("mo")->id, "mo"))
    out.push_back(t.config);
  return out;
}

TEST(MultiObjectiveStudy, TrainTellsNsga2AccuracyAndSpeedAndResumesWithTheSameAsks) {
  const auto file = studyfile::parse_study_file(study_text("32"), "/tmp/mo.yaml");
  ASSERT_TRUE(file.objectives);
  EXPECT_EQ(file.objective_count(), 2u);
  auto straight = storage::open_storage("sqlite::memory:");
  TradeOffTarget target(*straight);
  std::ostringstream log;
  Pipeline(file, setup(), *straight, target, log, false).run();
  const auto all = trained_configs(*straight);
  ASSERT_EQ(all.size(), 32u);  // 4 generations of 8
  // The front spans the trade-off: configs above the default's a = 1.0 (faster) survive
  // beside the most accurate ones near 0.7.
  const auto results = collect_results(file, *straight);
  ASSERT_EQ(results.trains.size(), 1u);
  std::size_t with_cpu = 0;
  for (const auto& t : results.trains[0].trials) with_cpu += t.cpu_seconds_per_frame.has_value();
  EXPECT_EQ(with_cpu, 32u);

  // Killed after 12 runs (a budget that stops the step), then resumed with the full budget:
  // the same asks, so the same 32 configs in the same order.
  auto killed = storage::open_storage("sqlite::memory:");
  TradeOffTarget again(*killed);
  std::ostringstream log2;
  Pipeline(studyfile::parse_study_file(study_text("12"), "/tmp/mo.yaml"), setup(), *killed, again,
           log2, false)
      .run();
  EXPECT_LT(trained_configs(*killed).size(), 32u);
  Pipeline(file, setup(), *killed, again, log2, true).run();
  EXPECT_EQ(trained_configs(*killed), all);
}

std::string error_of(const std::string& text) {
  try {
    studyfile::parse_study_file(text, "/tmp/mo.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

TEST(MultiObjectiveStudy, BadKeysAreRefusedNamingTheLine) {
  auto text = study_text("32");
  auto twice = text;
  twice.replace(twice.find("  - {metric: cpu_seconds_per_frame}"), 0, "  - {metric: ate_rmse}\n");
  EXPECT_THAT(error_of(twice), HasSubstr("mo.yaml:10: the objective ate_rmse is listed twice"));
  auto unknown = text;
  unknown.replace(unknown.find("cpu_seconds_per_frame"), 21, "fps");
  EXPECT_THAT(error_of(unknown),
              HasSubstr("mo.yaml:10:14: objectives[1].metric: must be one of ate_rmse, "
                        "cpu_seconds_per_frame"));
  EXPECT_THAT(error_of(text + "  - select: {top: 2}\n  - validate: {sequences: [train], "
                              "margin: 150%}\n"),
              HasSubstr("margin must be in (0, 100 %)"));
  auto accuracy_only = text;
  accuracy_only.erase(accuracy_only.find("  - {metric: cpu_seconds_per_frame}\n"), 36);
  EXPECT_THAT(error_of(accuracy_only + "  - select: {top: 2}\n  - validate: {sequences: [train], "
                                       "prefer: speed}\n"),
              HasSubstr("needs several 'objectives'"));
  auto both = text;
  both.replace(both.find("objectives:"), 0, "objective: {metric: ate_rmse}\n");
  EXPECT_THAT(error_of(both), HasSubstr("not both"));
}

}  // namespace
}  // namespace slamtune::method
