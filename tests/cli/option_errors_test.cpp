// Errors of the option parser read like every other bad input: `PROGRAM: error: OPTION: what
// to change`, exit 2. Negative counts and seeds are refused, not wrapped to 2^64 - n.
#include "cli_fixture.hpp"

namespace slamtune::cli_test {
namespace {

using OptionErrors = CliTest;

TEST_F(OptionErrors, ParserErrorsFollowTheHouseFormat) {
  const auto frames = slamtune("synth --out s --frames abc");
  EXPECT_EQ(frames.exit_code, 2) << frames.text;
  EXPECT_TRUE(frames.has("slamtune: error: --frames: 'abc' is not a value it takes"))
      << frames.text;
  EXPECT_FALSE(frames.has("Could not convert")) << frames.text;

  const auto twice = slamtune("synth --out s --preset kitti --preset small");
  EXPECT_EQ(twice.exit_code, 2) << twice.text;
  EXPECT_TRUE(twice.has("slamtune: error: --preset: given 2 times; give it at most 1 time"))
      << twice.text;

  const auto missing = slamtune("run --sequence s");
  EXPECT_EQ(missing.exit_code, 2) << missing.text;
  EXPECT_TRUE(missing.has("slamtune: error: --target is required")) << missing.text;

  if (!std::filesystem::exists(kBin / "stvo")) GTEST_SKIP() << "no stvo";
  const auto params = shell(program("stvo") + "--params /missing.yaml", dir);
  EXPECT_EQ(params.exit_code, 2) << params.text;
  EXPECT_TRUE(params.has("stvo: error: --params: file '/missing.yaml' does not exist"))
      << params.text;
}

TEST_F(OptionErrors, AnUnknownPreferenceIsRefusedBeforeTheStudyIsRead) {
  const auto prefer = slamtune("recommend /missing/study.yaml --prefer fast");
  EXPECT_EQ(prefer.exit_code, 2) << prefer.text;
  EXPECT_TRUE(prefer.has(
      "slamtune: error: --prefer: 'fast' is not a preference: use accuracy, speed or balanced"))
      << prefer.text;
}

TEST_F(OptionErrors, NegativeSeedsAreRefused) {
  const auto synth = slamtune("synth --out s --frames 4 --seed -1");
  EXPECT_EQ(synth.exit_code, 2) << synth.text;
  EXPECT_TRUE(synth.has("slamtune: error: --seed: must be 0 or more, got '-1'")) << synth.text;
  EXPECT_FALSE(std::filesystem::exists(dir / "s")) << "synth wrote a sequence";
  if (!std::filesystem::exists(kBin / "stvo")) GTEST_SKIP() << "no stvo";
  const auto stvo = shell(program("stvo") + "--print-params --seed -3", dir);
  EXPECT_EQ(stvo.exit_code, 2) << stvo.text;
  EXPECT_TRUE(stvo.has("stvo: error: --seed: must be 0 or more, got '-3'")) << stvo.text;
}

}  // namespace
}  // namespace slamtune::cli_test
