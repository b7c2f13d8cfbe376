// `slamtune run` checks what it is given before any run: --set against the target's parameter
// listing (name and range, stvo's own listing included), and --jobs as a count.
#include "cli_fixture.hpp"

namespace slamtune::cli_test {
namespace {

using RunChecks = CliTest;

TEST_F(RunChecks, SetIsCheckedAgainstTheTargetsParametersBeforeAnyRun) {
  sequence();
  write_file(dir / "fake.yaml", fake_target((kBin / "fake_slam").string()));
  const auto above = slamtune(
      "run --target fake.yaml --sequence seq --set noise=2 "
      "--storage sqlite:runs.db");
  EXPECT_EQ(above.exit_code, 2) << above.text;
  EXPECT_TRUE(
      above.has("slamtune: error: --set: noise=2 is outside the range the target "
                "accepts, [0, 1]"))
      << above.text;
  EXPECT_FALSE(std::filesystem::exists(dir / "runs.db")) << "a run was stored";

  if (!std::filesystem::exists(kBin / "stvo")) GTEST_SKIP() << "no stvo";
  write_file(dir / "stvo.yaml", "kind: stvo\n");
  const auto below = slamtune(
      "run --target stvo.yaml --sequence seq "
      "--set ORBextractor.nFeatures=50 --storage sqlite:runs.db");
  EXPECT_EQ(below.exit_code, 2) << below.text;
  EXPECT_TRUE(
      below.has("--set: ORBextractor.nFeatures=50 is outside the range the target "
                "accepts, [100, 8000]"))
      << below.text;
  const auto unknown = slamtune(
      "run --target stvo.yaml --sequence seq --set Nope.nothing=1 "
      "--storage sqlite:runs.db");
  EXPECT_EQ(unknown.exit_code, 2) << unknown.text;
  EXPECT_TRUE(unknown.has("--set: the target has no parameter 'Nope.nothing'")) << unknown.text;
  EXPECT_FALSE(std::filesystem::exists(dir / "runs.db")) << "a run was stored";
}

TEST_F(RunChecks, NegativeJobsAreRefusedByRunAndStudyRun) {
  sequence();
  write_file(dir / "fake.yaml", fake_target((kBin / "fake_slam").string()));
  const auto run = slamtune("run --target fake.yaml --sequence seq --jobs -1");
  EXPECT_EQ(run.exit_code, 2) << run.text;
  EXPECT_TRUE(run.has("slamtune: error: --jobs: must be 0 or more, got '-1'")) << run.text;
  write_file(dir / "study.yaml",
             "study: s\ntarget: fake.yaml\nsequences: {train: seq}\nspace:\n"
             "  noise: {type: float, min: 0.01, max: 0.2}\nsteps:\n"
             "  - baseline: {sequences: [train], repeats: 2}\n");
  const auto study = slamtune("study run study.yaml -j -1");
  EXPECT_EQ(study.exit_code, 2) << study.text;
  EXPECT_TRUE(study.has("slamtune: error: --jobs: must be 0 or more, got '-1'")) << study.text;
  EXPECT_FALSE(study.has("[baseline]")) << study.text;
}

}  // namespace
}  // namespace slamtune::cli_test
