// The multi-objective report's parts (issue 34): the front of a stage, the hypervolume curve by
// hand, the non-dominated table, and the two figures drawn.
#include "report/pareto_report.hpp"

#include <cairo.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "report_test_files.hpp"

namespace slamtune::report {
namespace {

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::path(SLAMTUNE_BINARY_DIR) / "test-scratch" / "report";
  std::filesystem::create_directories(dir);
  return dir / name;
}

using testing::inked;

const ParetoStage kTraining = {"training",
                               {{"a=1", 1.0, 0.04},
                                {"a=2", 1.1, 0.02},
                                {"a=3", 1.2, 0.03},  // dominated by a=2
                                {"a=4", 1.5, 0.01},
                                {"a=5", 0.9, 0.05}}};

TEST(ParetoReport, FrontOfAStage) {
  std::vector<std::string> front;
  for (const auto& p : pareto_front_of(kTraining.points)) front.push_back(p.config);
  EXPECT_EQ(front, (std::vector<std::string>{"a=5", "a=1", "a=2", "a=4"}));
  EXPECT_TRUE(pareto_front_of({}).empty());
}

TEST(ParetoReport, HypervolumeCurveByHand) {
  // Against (4, 4): (1, 3) -> 3; a failure -> 3; (3, 3) dominated -> 3; (2, 2) -> 3 + 2;
  // (3, 1) -> 6; (0.5, 0.5) dominates all -> 3.5 x 3.5.
  const std::vector<std::optional<ParetoPoint>> trials = {
      ParetoPoint{"", 1, 3}, std::nullopt,          ParetoPoint{"", 3, 3},
      ParetoPoint{"", 2, 2}, ParetoPoint{"", 3, 1}, ParetoPoint{"", 0.5, 0.5}};
  const auto curve =
      hypervolume_curve("nsga2", {1, 2, 3, 4, 5, 6}, trials, ParetoPoint{"", 4.0, 4.0});
  EXPECT_EQ(curve.optimizer, "nsga2");
  EXPECT_EQ(curve.runs, (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(curve.hypervolume, (std::vector<double>{3, 3, 3, 5, 6, 12.25}));
}

TEST(ParetoReport, NonDominatedTableWithRatiosToTheDefault) {
  const auto table =
      non_dominated_table(kTraining, ParetoPoint{"", 1.0, 0.04}, "ate_rmse", "cpu_s_per_frame");
  EXPECT_EQ(table.name, "pareto_training");
  EXPECT_EQ(table.columns, (std::vector<std::string>{"config", "ate_rmse", "cpu_s_per_frame",
                                                     "error_ratio", "speedup"}));
  ASSERT_EQ(table.rows.size(), 4u);
  EXPECT_EQ(std::get<std::string>(table.rows[0][0]), "a=5");
  EXPECT_DOUBLE_EQ(std::get<double>(table.rows[2][3]), 1.1);  // a=2: 10 % worse
  EXPECT_DOUBLE_EQ(std::get<double>(table.rows[2][4]), 2.0);  // twice as fast
  EXPECT_EQ(non_dominated_table(kTraining, std::nullopt, "a", "c").columns.size(), 3u);
}

TEST(ParetoReport, FiguresAreDrawn) {
  const auto pareto = scratch("pareto.png");
  const ParetoStage test = {"test", {{"a=2", 1.05, 0.021}, {"default", 1.0, 0.041}}};
  plot_pareto({kTraining, test}, ParetoPoint{"default", 1.0, 0.04}, ParetoPoint{"a=2", 1.1, 0.02},
              "ATE RMSE (m)", "CPU seconds per frame", pareto);
  EXPECT_GT(inked(pareto), 2000);
  const auto hv = scratch("hypervolume.png");
  plot_hypervolume(
      {hypervolume_curve("nsga2", {1, 2, 3},
                         {ParetoPoint{"", 1, 3}, ParetoPoint{"", 2, 2}, ParetoPoint{"", 3, 1}},
                         ParetoPoint{"", 4, 4}),
       hypervolume_curve("random", {1, 2, 3},
                         {ParetoPoint{"", 2, 3}, std::nullopt, ParetoPoint{"", 3, 2}},
                         ParetoPoint{"", 4, 4})},
      hv);
  EXPECT_GT(inked(hv), 2000);
}

TEST(ParetoReport, AccuracySpeedSectionOfTheTrainSteps) {
  method::TrainResult train;
  train.name = "rs";
  train.optimizer = "random";
  const auto trial = [](double a, std::optional<double> objective, std::optional<double> cpu) {
    method::TrainTrialView t;
    t.config = {{"a", ParamValue{a}}};
    t.objective = objective;
    t.finished = true;
    t.runs = 2;
    t.cpu_seconds_per_frame = cpu;
    return t;
  };
  train.trials = {trial(1.0, 1.0, 0.04), trial(2.0, 1.1, 0.02), trial(3.0, std::nullopt, 0.01),
                  trial(4.0, 1.2, 0.03), trial(5.0, 0.9, std::nullopt)};
  train.trials[3].confirms = true;  // a confirming re-run is not a point of its own
  const auto stage = training_stage(train);
  ASSERT_EQ(stage.points.size(), 2u);  // the failed, the confirming and the unknown one are out
  const auto dir = scratch("").parent_path() / "accuracy-speed";
  std::filesystem::create_directories(dir);
  studyfile::StudyFile file;
  method::StudyResults results;
  results.trains = {train};
  const auto section = accuracy_speed_section(file, results, FigureFiles{dir, true});
  ASSERT_TRUE(section);
  EXPECT_EQ(section->heading, "Accuracy and speed");
  EXPECT_EQ(section->figures.size(), 2u);  // the front and the hypervolume
  ASSERT_EQ(section->tables.size(), 1u);
  EXPECT_EQ(section->tables[0].rows.size(), 2u);  // both are on the front
  EXPECT_GT(inked(dir / "hypervolume.png"), 1000);
  method::TrainResult unknown = train;
  for (auto& t : unknown.trials) t.cpu_seconds_per_frame.reset();
  results.trains = {unknown};
  EXPECT_FALSE(accuracy_speed_section(file, results, FigureFiles{dir, false}));
}

// A target whose runs report no CPU time (a stand-in, a system that does not say): every cost
// is 0 and every hypervolume 0. The figures are still drawn, in finite time.
TEST(ParetoReport, FiguresOfZeroCostsAreDrawn) {
  const ParetoStage flat = {"training", {{"a=1", 1.0, 0.0}, {"a=2", 1.1, 0.0}}};
  const auto pareto = scratch("pareto-flat.png");
  plot_pareto({flat}, std::nullopt, std::nullopt, "objective", "CPU seconds per frame", pareto);
  EXPECT_GT(inked(pareto), 1000);
  const auto hv = scratch("hypervolume-flat.png");
  plot_hypervolume(
      {hypervolume_curve("random", {1, 2}, {ParetoPoint{"", 1.0, 0.0}, ParetoPoint{"", 1.1, 0.0}},
                         ParetoPoint{"", 1.21, 0.0})},
      hv);
  EXPECT_GT(inked(hv), 1000);
  // The first trial of a study: one point, one hypervolume.
  const ParetoStage one = {"training", {{"a=1", 1.0, 0.02}}};
  plot_pareto({one}, std::nullopt, std::nullopt, "objective", "CPU seconds per frame", pareto);
  EXPECT_GT(inked(pareto), 1000);
  plot_hypervolume(
      {hypervolume_curve("random", {2}, {ParetoPoint{"", 1.0, 0.02}}, ParetoPoint{"", 1.1, 0.022})},
      hv);
  EXPECT_GT(inked(hv), 1000);
}

}  // namespace
}  // namespace slamtune::report
