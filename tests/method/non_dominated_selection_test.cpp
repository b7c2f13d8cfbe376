// Selection of the non-dominated set of trained configs (issue 34), on hand-made fronts.
#include "method/non_dominated_selection.hpp"

#include <gtest/gtest.h>

namespace slamtune::method {
namespace {

TEST(NonDominatedSelection, KeepsTheFrontOrderedByAccuracy) {
  // (ATE ratio, CPU s per frame)
  const std::vector<ConfigObjectives> configs = {
      {{1.00, 0.040}},                     // 0: the most accurate of those passing eq. 4.1
      {{1.05, 0.020}},                     // 1
      {{1.05, 0.025}},                     // 2: dominated by 1
      {{1.20, 0.010}},                     // 3: the fastest
      {{0.90, 0.005}, 0.0, true},          // 4: dominates all, but a run failed
      {{1.10, 0.015}},                     // 5
      {{0.95, 0.030}, 0.0, false, false},  // 6: dominates 0, but failed eq. 4.1
      {{1.05, 0.020}},                     // 7: a copy of 1: on the front too
  };
  // Without eq. 4.1, 6 competes and dominates 0.
  EXPECT_EQ(select_non_dominated(configs, false, 0), (std::vector<std::size_t>{6, 1, 7, 5, 3}));
  EXPECT_EQ(select_non_dominated(configs, true, 0), (std::vector<std::size_t>{0, 1, 7, 5, 3}));
}

TEST(NonDominatedSelection, ATopOfTheFrontIsSpreadAlongIt) {
  const std::vector<ConfigObjectives> configs = {
      {{1.00, 0.040}}, {{1.01, 0.039}}, {{1.10, 0.020}}, {{1.30, 0.010}}, {{1.31, 0.0099}}};
  // The extremes first (0 and 4), then the most isolated interior config (2), not 1 or 3,
  // each a near-copy of an extreme.
  EXPECT_EQ(select_non_dominated(configs, false, 3), (std::vector<std::size_t>{0, 2, 4}));
}

TEST(NonDominatedSelection, ConstraintsComeFirst) {
  std::vector<ConfigObjectives> configs = {{{1.0, 0.04}, 0.5}, {{1.2, 0.05}}, {{1.3, 0.03}}};
  // 0 is better in both objectives but breaks a constraint: the feasible front is 1 and 2.
  EXPECT_EQ(select_non_dominated(configs, false, 0), (std::vector<std::size_t>{1, 2}));
  // With no feasible config, the least violation.
  configs[1].violation = 0.2;
  configs[2].violation = 0.3;
  EXPECT_EQ(select_non_dominated(configs, false, 0), (std::vector<std::size_t>{1}));
  EXPECT_TRUE(select_non_dominated({}, false, 0).empty());
}

TEST(NonDominatedSelection, ViolationAndDirection) {
  ObjectiveSpec rate;
  rate.metric = ObjectiveMetric::failure_rate;
  rate.at_most = 0.1;
  ObjectiveSpec cpu;
  cpu.metric = ObjectiveMetric::cpu_seconds_per_frame;
  cpu.at_most = 0.02;
  EXPECT_DOUBLE_EQ(
      constraint_violation({rate, cpu}, {{ObjectiveMetric::failure_rate, 0.05},
                                         {ObjectiveMetric::cpu_seconds_per_frame, 0.01}}),
      0.0);
  // 0.15 against 0.1: 50 % over; 0.03 against 0.02: 50 % over.
  EXPECT_DOUBLE_EQ(
      constraint_violation({rate, cpu}, {{ObjectiveMetric::failure_rate, 0.15},
                                         {ObjectiveMetric::cpu_seconds_per_frame, 0.03}}),
      1.0);
  EXPECT_DOUBLE_EQ(constraint_violation({rate}, {}), 1.0);  // unknown: violated
  ObjectiveSpec zero = rate;
  zero.at_most = 0.0;
  EXPECT_DOUBLE_EQ(constraint_violation({zero}, {{ObjectiveMetric::failure_rate, 0.25}}), 0.25);
  ObjectiveSpec higher;
  higher.lower_is_better = false;
  EXPECT_DOUBLE_EQ(minimised(higher, 3.0), -3.0);
  EXPECT_DOUBLE_EQ(minimised(cpu, 3.0), 3.0);
}

}  // namespace
}  // namespace slamtune::method
