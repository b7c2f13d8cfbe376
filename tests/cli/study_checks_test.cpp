// Everything a study file says is checked before its first run: a train step's optimiser (its
// kind, every key, each value it refuses) is reported by `study run` before the baseline starts.
#include "cli_fixture.hpp"

namespace slamtune::cli_test {
namespace {

class StudyChecks : public CliTest {
 protected:
  // A study of fake_slam: a baseline, then a train step with `optimizer`.
  void write_study(const std::string& optimizer) const {
    write_file(dir / "t.yaml", fake_target((kBin / "fake_slam").string()));
    write_file(dir / "study.yaml",
               "study: s\ntarget: t.yaml\nsequences: {train: seq}\nspace:\n"
               "  noise: {type: float, min: 0.01, max: 0.2}\nsteps:\n"
               "  - baseline: {sequences: [train], repeats: 2}\n"
               "  - train:\n      sequences: [train]\n      optimizer: " +
                   optimizer + "\n      budget: {runs: 4}\n");
  }
};

TEST_F(StudyChecks, ABadOptimiserIsReportedBeforeTheBaselineRuns) {
  sequence();
  const struct {
    const char* optimizer;
    const char* message;
  } cases[] = {
      {"{kind: annealing}", "study.yaml:10:25: steps[1].train.optimizer.kind: must be one of grid"},
      {"{kind: ga, population: 30}",
       "study.yaml:10:41: steps[1].train.optimizer.population: must be a whole number >= 4 and a "
       "multiple of 4 (got 30)"},
      {"{kind: tpe, gamma: 2}",
       "study.yaml:10:37: steps[1].train.optimizer.gamma: must be a number strictly between 0 and "
       "1 (got 2)"},
      {"{kind: random, populaton: 8}", "unknown key 'populaton' in steps[1].train.optimizer"},
  };
  for (const auto& c : cases) {
    write_study(c.optimizer);
    std::filesystem::remove(dir / "s.db");
    const auto out = slamtune("study run study.yaml");
    EXPECT_EQ(out.exit_code, 2) << c.optimizer << "\n" << out.text;
    EXPECT_TRUE(out.has(c.message)) << c.optimizer << "\n" << out.text;
    EXPECT_FALSE(out.has("[baseline]")) << c.optimizer << "\n" << out.text;
  }
}

// Every default run crashes: the baseline line has no mean, std or CI (no zeros stand in).
TEST_F(StudyChecks, ABaselineWhoseRunsAllFailedPrintsNoNumbers) {
  sequence();
  write_file(dir / "t.yaml", fake_target((kBin / "fake_slam").string(), "segv"));
  write_file(dir / "study.yaml",
             "study: s\ntarget: t.yaml\nsequences: {a: seq}\nspace:\n"
             "  noise: {type: float, min: 0.01, max: 0.2}\nsteps:\n"
             "  - baseline: {sequences: [a], repeats: 2}\n");
  const auto out = slamtune("study run study.yaml");
  EXPECT_TRUE(out.has("[baseline] a: 0 runs, 2 failed: no ATE, every default run failed"))
      << out.text;
  EXPECT_FALSE(out.has("mean 0.00000")) << out.text;
  EXPECT_EQ(out.exit_code, 2) << out.text;
}

// A validate step added to a study whose test step is stored: the test tested the selection
// unraced, so the new race would leave it stale. Refused, as a raised train budget is.
TEST_F(StudyChecks, AValidateStepAddedBeforeAStoredTestIsRefusedNamingItsLine) {
  sequence("train", 1);
  const std::string validation = validation_sequences();
  sequence("test", 3);
  write_file(dir / "t.yaml", fake_target((kBin / "fake_slam").string()));
  const std::string head =
      "study: s\ntarget: t.yaml\nsequences: {train: train, test: test, " + validation +
      "}\nspace:\n"
      "  noise: {type: float, min: 0.01, max: 0.2}\nsteps:\n"
      "  - baseline: {sequences: [train, test], repeats: 2}\n"
      "  - train: {sequences: [train], optimizer: {kind: random}, budget: {runs: 2},\n"
      "            parameters: space}\n"
      "  - select: {top: 1, fallback: best}\n";
  const std::string test = "  - test: {sequences: [test], repeats: 2}\n";
  write_file(dir / "study.yaml", head + test);
  const auto first = slamtune("study run study.yaml");
  ASSERT_EQ(first.exit_code, 0) << first.text;
  write_file(
      dir / "study.yaml",
      head + "  - validate: {sequences: [v1, v2, v3, v4, v5], candidates: 1, repeats: 2}\n" + test);
  const auto again = slamtune("study run study.yaml --resume");
  EXPECT_EQ(again.exit_code, 2) << again.text;
  EXPECT_TRUE(
      again.has("study.yaml:11: validate 'validate' is new, but test stored results of "
                "the candidates before any race"))
      << again.text;
  EXPECT_FALSE(again.has("[validate] starting")) << again.text;
}

// A study of the default's baseline alone needs no space:; a step that tunes does, and says so.
TEST_F(StudyChecks, ABaselineOnlyStudyNeedsNoSpace) {
  sequence();
  write_file(dir / "t.yaml", fake_target((kBin / "fake_slam").string()));
  write_file(dir / "study.yaml",
             "study: s\ntarget: t.yaml\nsequences: {a: seq}\nsteps:\n"
             "  - baseline: {sequences: [a], repeats: 3}\n");
  const auto out = slamtune("study run study.yaml");
  EXPECT_EQ(out.exit_code, 0) << out.text;
  EXPECT_TRUE(out.has("[baseline] a: 3 runs, 0 failed, mean")) << out.text;
  const auto report = slamtune("report study.yaml --out report");
  EXPECT_EQ(report.exit_code, 0) << report.text;

  write_file(dir / "tuning.yaml",
             "study: t\ntarget: t.yaml\nsequences: {a: seq}\nsteps:\n"
             "  - baseline: {sequences: [a], repeats: 3}\n"
             "  - train: {sequences: [a], optimizer: {kind: random}, "
             "budget: {runs: 4}}\n");
  const auto tuning = slamtune("study run tuning.yaml");
  EXPECT_EQ(tuning.exit_code, 2) << tuning.text;
  EXPECT_TRUE(tuning.has("tuning.yaml:6: train 'train' changes parameters: add 'space:'"))
      << tuning.text;
}

}  // namespace
}  // namespace slamtune::cli_test
