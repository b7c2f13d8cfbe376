// `slamtune ablation` on a stored study: asking again with other arguments is another ablation
// (refused under the same --name, never the old answer printed as the new one), and a target
// config whose runs all fail is said to fail, never given a mean, gain or p-value.
#include "cli_fixture.hpp"

namespace slamtune::cli_test {
namespace {

class AblationChecks : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    if (IsSkipped()) return;
    sequence();
    // fake_slam's --mode is a parameter: mode=segv crashes every run.
    write_file(dir / "t.yaml",
               std::string("kind: command\nexecutable: ") + (kBin / "fake_slam").string() +
                   "\ncommand: [\"{executable}\", --truth, \"{sequence}/poses.txt\", --first, "
                   "\"{first_frame}\", --frames, \"10\", --output, \"{output}\", --seed, "
                   "\"{seed}\", --mode, \"{param:mode}\", --noise, \"{param:noise}\"]\n"
                   "timeout: 20s\nparameters:\n"
                   "  - {name: noise, type: float, default: 0.2, min: 0, max: 1.0}\n"
                   "  - {name: mode, type: categorical, default: good, choices: [good, segv]}\n");
    write_file(dir / "study.yaml",
               "study: s\ntarget: t.yaml\nsequences: {a: seq}\nspace:\n"
               "  noise: {type: float, min: 0.01, max: 0.3}\n"
               "  mode: {type: categorical, values: [good, segv]}\nsteps:\n"
               "  - baseline: {sequences: [a], repeats: 2}\n");
    const auto baseline = slamtune("study run study.yaml");
    ASSERT_EQ(baseline.exit_code, 0) << baseline.text;
  }
};

TEST_F(AblationChecks, ASecondAblationWithOtherArgumentsIsRefusedNamingTheName) {
  const auto first = slamtune("ablation study.yaml --to noise=0.01 --sequences a --repeats 2");
  ASSERT_EQ(first.exit_code, 0) << first.text;
  const auto again = slamtune("ablation study.yaml --to noise=0.01 --sequences a --repeats 2");
  EXPECT_EQ(again.exit_code, 0) << again.text;
  EXPECT_TRUE(again.has("[ablation] done")) << again.text;
  const auto other = slamtune("ablation study.yaml --to noise=0.05 --sequences a --repeats 3");
  EXPECT_EQ(other.exit_code, 2) << other.text;
  EXPECT_TRUE(other.has("ablation 'ablation' is stored with")) << other.text;
  EXPECT_TRUE(other.has("give it another name (slamtune ablation --name NAME)")) << other.text;
  EXPECT_FALSE(other.has("[ablation] done")) << other.text;
  const auto named =
      slamtune("ablation study.yaml --to noise=0.05 --sequences a --repeats 2 --name second");
  EXPECT_EQ(named.exit_code, 0) << named.text;
  EXPECT_TRUE(named.has("[second] stage 1: noise=0.05")) << named.text;
}

TEST_F(AblationChecks, ATargetConfigWhoseRunsAllFailIsSaidToFail) {
  const auto out = slamtune("ablation study.yaml --to mode=segv --sequences a --repeats 2");
  EXPECT_EQ(out.exit_code, 1) << out.text;
  EXPECT_TRUE(out.has("every run of this config failed, no ATE")) << out.text;
  EXPECT_TRUE(out.has("[ablation] the target config mode=segv fails")) << out.text;
  EXPECT_FALSE(out.has("mean ATE inf")) << out.text;
  EXPECT_FALSE(out.has("gain +0.0 %")) << out.text;
}

}  // namespace
}  // namespace slamtune::cli_test
