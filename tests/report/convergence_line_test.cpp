// The convergence figure's line: the best full-fidelity objective so far, kept at the ends of
// each flat stretch only. Drawn as a polyline, the kept points give the same picture as one
// point per trial: every dropped point lies on a flat segment between two kept ones.
#include "report/convergence_line.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <optional>
#include <vector>

namespace slamtune::report {
namespace {

method::TrainTrialView trial(std::optional<double> objective, double fraction = 1.0) {
  method::TrainTrialView view;
  view.objective = objective;
  view.frames_fraction = fraction;
  view.runs = 2;
  view.run_seconds = 4.0;
  return view;
}

TEST(ConvergenceLine, KeepsBothEndsOfEachFlatStretchAndNothingBeforeTheFirstObjective) {
  method::TrainResult train;
  // No objective yet, a failure, a partial-fidelity one (not comparable): no point for them.
  train.trials.push_back(trial(std::nullopt));
  train.trials.push_back(trial(0.1, 0.5));
  // From the 3rd trial on, the best so far is 5 5 5 3 3 2 2 2 2 (7, 6, 4, 9, 8 and 2.5 change
  // nothing): three flat stretches, each kept by its two ends.
  for (const auto objective : {5.0, 7.0, 6.0, 3.0, 4.0, 2.0, 9.0, 8.0, 2.5})
    train.trials.push_back(trial(objective));
  const auto line = convergence_line(train, 2);
  // Trial i (0-based) ends at 2 (i + 1) runs and 2 (i + 1) seconds (4 s / 2 workers).
  EXPECT_EQ(line.runs, (std::vector<double>{6, 10, 12, 14, 16, 22}));
  EXPECT_EQ(line.seconds, line.runs);
  EXPECT_EQ(line.best, (std::vector<double>{5, 5, 3, 3, 2, 2}));

  // The same picture as a point per trial: each trial's best so far is the kept line's value
  // at its runs (a step function: flat from a kept point to the next).
  double best = std::numeric_limits<double>::infinity();
  double runs = 0;
  for (const auto& t : train.trials) {
    runs += static_cast<double>(t.runs);
    if (t.full_fidelity() && t.objective) best = std::min(best, *t.objective);
    if (best == std::numeric_limits<double>::infinity()) continue;
    std::size_t at = 0;
    while (at + 1 < line.runs.size() && line.runs[at + 1] <= runs) ++at;
    EXPECT_EQ(line.best[at], best) << "at " << runs << " runs";
  }
}

TEST(ConvergenceLine, AStretchOfOneIsOnePointAndNoObjectiveIsNoLine) {
  method::TrainResult train;
  train.trials.push_back(trial(std::nullopt));
  EXPECT_TRUE(convergence_line(train, 1).best.empty());
  train.trials.push_back(trial(0.4));
  auto line = convergence_line(train, 1);
  EXPECT_EQ(line.runs, (std::vector<double>{4}));
  EXPECT_EQ(line.seconds, (std::vector<double>{8}));
  EXPECT_EQ(line.best, (std::vector<double>{0.4}));
  train.trials.push_back(trial(0.2));
  line = convergence_line(train, 0);  // no workers recorded: counted as one
  EXPECT_EQ(line.runs, (std::vector<double>{4, 6}));
  EXPECT_EQ(line.seconds, (std::vector<double>{8, 12}));
  EXPECT_EQ(line.best, (std::vector<double>{0.4, 0.2}));
}

}  // namespace
}  // namespace slamtune::report
