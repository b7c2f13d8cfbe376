// `slamtune ape` checks its input before any work: the figure's format, the association's
// --max-diff and --n-to-align, and a folder given where a trajectory file belongs.
#include "cli_fixture.hpp"

namespace slamtune::cli_test {
namespace {

class ApeChecks : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    if (IsSkipped()) return;
    const auto made = slamtune("traj generate ref.txt est.txt --poses 50");
    ASSERT_EQ(made.exit_code, 0) << made.text;
  }
};

TEST_F(ApeChecks, AnUnknownFigureFormatIsRefusedBeforeTheTable) {
  const auto out = slamtune("ape ref.txt est.txt --plot x.jpg");
  EXPECT_EQ(out.exit_code, 2) << out.text;
  EXPECT_TRUE(out.has("slamtune: error: --plot: 'x.jpg': unknown plot format")) << out.text;
  EXPECT_FALSE(out.has("rmse")) << "the table was printed first:\n" << out.text;
  const auto rpe = slamtune("rpe ref.txt est.txt --plot x.jpg");
  EXPECT_EQ(rpe.exit_code, 2) << rpe.text;
  EXPECT_FALSE(rpe.has("rmse")) << rpe.text;
}

TEST_F(ApeChecks, ANegativeMaxDiffAndZeroPosesToAlignAreRefused) {
  const auto diff = slamtune("ape ref.txt est.txt --max-diff -1");
  EXPECT_EQ(diff.exit_code, 2) << diff.text;
  EXPECT_TRUE(diff.has("slamtune: error: --max-diff: must be 0 or more seconds, got '-1'"))
      << diff.text;
  const auto align = slamtune("ape ref.txt est.txt --align se3 --n-to-align 0");
  EXPECT_EQ(align.exit_code, 2) << align.text;
  EXPECT_TRUE(align.has("slamtune: error: --n-to-align: must be 1 or more")) << align.text;
  EXPECT_EQ(slamtune("ape ref.txt est.txt --align se3 --n-to-align 10").exit_code, 0);
}

TEST_F(ApeChecks, AFolderGivenAsATrajectoryIsNamedAsAFolder) {
  std::filesystem::create_directories(dir / "folder");
  const auto out = slamtune("ape folder est.txt");
  EXPECT_EQ(out.exit_code, 2) << out.text;
  EXPECT_TRUE(out.has("slamtune: error: folder: is a folder, not a trajectory file")) << out.text;
  EXPECT_FALSE(out.has("read error")) << out.text;
}

}  // namespace
}  // namespace slamtune::cli_test
