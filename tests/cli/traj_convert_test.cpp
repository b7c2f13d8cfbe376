// `traj convert` of a KITTI file (no stamps) to TUM takes the stamps from --times, and without
// them refuses instead of inventing 0, 1, 2 s.
#include "cli_fixture.hpp"

namespace slamtune::cli_test {
namespace {

using TrajConvert = CliTest;

TEST_F(TrajConvert, KittiToTumNeedsTheSequencesTimes) {
  write_file(dir / "poses.txt",
             "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 1 0 1 0 0 0 0 1 0\n1 0 0 2 0 1 0 0 0 0 1 0\n");
  write_file(dir / "times.txt", "0.5\n0.6\n0.7\n");
  const auto refused = slamtune("traj convert poses.txt out.tum --to tum");
  EXPECT_EQ(refused.exit_code, 2) << refused.text;
  EXPECT_TRUE(refused.has("slamtune: error: poses.txt: has no time stamps (KITTI poses)"))
      << refused.text;
  EXPECT_TRUE(refused.has("--times FILE")) << refused.text;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.tum"));

  const auto converted = slamtune("traj convert poses.txt out.tum --to tum --times times.txt");
  ASSERT_EQ(converted.exit_code, 0) << converted.text;
  const std::string tum = read_file(dir / "out.tum");
  std::istringstream lines(tum);
  std::vector<double> stamps;
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line[0] != '#') stamps.push_back(std::stod(line));
  ASSERT_EQ(stamps.size(), 3u) << tum;
  EXPECT_DOUBLE_EQ(stamps[0], 0.5);
  EXPECT_DOUBLE_EQ(stamps[2], 0.7);
}

}  // namespace
}  // namespace slamtune::cli_test
