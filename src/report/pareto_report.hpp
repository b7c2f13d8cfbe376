#pragma once
// What a multi-objective study's report shows (issue 34): the accuracy-cost plane with each
// stage's points and its front (training, validation, test; the default and the recommended
// config marked), the hypervolume against runs per optimiser, and the non-dominated table.
// Both objectives are minimised (e.g. ATE against CPU seconds per frame).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "method/study_results.hpp"
#include "report/html_page.hpp"
#include "report/study_sections.hpp"
#include "report/table.hpp"

namespace slamtune::report {

struct ParetoPoint {
  std::string config;  // config_key, for the table
  double accuracy = 0.0;
  double cost = 0.0;
};

struct ParetoStage {
  std::string name;  // "training", "validation", "test"
  std::vector<ParetoPoint> points;
};

// A train step's trials as (training objective, CPU seconds per frame): the finished trials of
// the whole sequence (no prefix, no confirming re-run) that have both; a failed trial has no
// objective and is left out. Its name is the step's.
ParetoStage training_stage(const method::TrainResult& train);

// The points of `points` no other point dominates, by accuracy then cost (the staircase order).
std::vector<ParetoPoint> pareto_front_of(const std::vector<ParetoPoint>& points);

// One scatter per stage in its colour, its front joined as a staircase, the default as a black
// cross-like marker and the recommended config as a large ring, when given.
void plot_pareto(const std::vector<ParetoStage>& stages,
                 const std::optional<ParetoPoint>& default_point,
                 const std::optional<ParetoPoint>& recommended, const std::string& accuracy_label,
                 const std::string& cost_label, const std::filesystem::path& file);

struct HypervolumeCurve {
  std::string optimizer;
  std::vector<double> runs;         // runs spent after each trial
  std::vector<double> hypervolume;  // of the successes so far, against the reference
};
// The curve of a train step: after each trial (in order), the hypervolume of the (accuracy,
// cost) points told so far (nullopt: a failed trial) against `reference`.
HypervolumeCurve hypervolume_curve(std::string optimizer, const std::vector<double>& runs,
                                   const std::vector<std::optional<ParetoPoint>>& trials,
                                   const ParetoPoint& reference);
void plot_hypervolume(const std::vector<HypervolumeCurve>& curves,
                      const std::filesystem::path& file);

// The non-dominated configs of a stage, most accurate first: config, accuracy, cost, and the
// ratios to the default's when given (ATE ratio, speed-up = default cost / cost).
Table non_dominated_table(const ParetoStage& stage, const std::optional<ParetoPoint>& default_point,
                          const std::string& accuracy_name, const std::string& cost_name);

// The report's and the dashboard's "Accuracy and speed" section: every train step's trials and
// front (plot_pareto), the hypervolume of each step's front against its runs (reference: 10 %
// beyond the worst objective and CPU time of any step's trials, so the steps compare), and each
// step's non-dominated table. nullopt when no train step has a trial with both values.
// A study whose validate step ran the trade-off race adds the held-out plane: each raced
// candidate's error ratio against its cost ratio to the default on the validation sequences,
// and the recommended config's on each test sequence, the default at (1, 1).
std::optional<Section> accuracy_speed_section(const studyfile::StudyFile& file,
                                              const method::StudyResults& results,
                                              const FigureFiles& files);

}  // namespace slamtune::report
