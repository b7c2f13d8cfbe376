#include "exec/run_job.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "../studyfile/tiny_sequences.hpp"
#include "../target/fixture.hpp"
#include "core/input_error.hpp"

namespace slamtune::exec {
namespace {

using slamtune::testing::program;
using slamtune::testing::TempDir;

// A sequence the dataset layer accepts: real (tiny) PNGs, calib.txt, times.txt, poses.txt.
std::filesystem::path write_sequence(const std::filesystem::path& dir, int frames) {
  const auto root = dir / "seq" / "04";
  std::filesystem::create_directories(root / "image_0");
  std::filesystem::create_directories(root / "image_1");
  const cv::Mat image(8, 16, CV_8UC1, cv::Scalar(128));
  std::ofstream times(root / "times.txt"), poses(root / "poses.txt");
  for (int i = 0; i < frames; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", i);
    cv::imwrite((root / "image_0" / name).string(), image);
    cv::imwrite((root / "image_1" / name).string(), image);
    times << 0.1 * i << "\n";
    const double a = 0.05 * i;
    poses << std::cos(a) << " 0 " << std::sin(a) << " " << 20 * std::sin(a) << " 0 1 0 0 "
          << -std::sin(a) << " 0 " << std::cos(a) << " " << 20 * (1 - std::cos(a)) << "\n";
  }
  std::ofstream(root / "calib.txt") << "P0: 700 0 8 0 0 700 4 0 0 0 1 0\n"
                                       "P1: 700 0 8 -380 0 700 4 0 0 0 1 0\n";
  return root;
}

class RunJobTest : public ::testing::Test {
 protected:
  TempDir dir;
  std::filesystem::path sequence = write_sequence(dir.path(), 30);
  std::filesystem::path target_file = dir / "stvo.yaml";
  void SetUp() override {
    std::ofstream(target_file) << "kind: stvo\nexecutable: " << program("fake_stvo").string()
                               << "\nparameters_from: [--print-params, --json]\ntimeout: 30s\n";
  }
  RunJobOptions options() {
    RunJobOptions o;
    o.target_file = target_file;
    o.sequence = sequence;
    o.frames = "5:25";
    o.assignments = {"noise=0.1"};
    o.repeats = 4;
    o.jobs = 2;
    o.storage = "sqlite:" + (dir / "runs.db").string();
    o.progress = ProgressMode::none;
    return o;
  }
};

TEST_F(RunJobTest, RepeatsWithDistinctSeedsStatisticsAndResume) {
  const RunJobResult first = run_job(options());
  ASSERT_EQ(first.runs.size(), 4u);
  EXPECT_EQ(first.statistics.ok, 4);
  EXPECT_EQ(first.sequence.first_frame, 5u);
  EXPECT_EQ(first.sequence.end_frame, 25u);
  std::set<std::uint64_t> seeds;
  for (const auto& run : first.runs) seeds.insert(run.spec.seed);
  EXPECT_EQ(seeds.size(), 4u);
  EXPECT_GT(first.statistics.ate.mean, 0.05);
  EXPECT_GT(first.statistics.ate.half_width, 0.0);
  const auto json = to_json(first);
  EXPECT_EQ(json["statistics"]["ok"], 4);
  EXPECT_EQ(json["config"]["noise"], 0.1);
  EXPECT_NE(format_summary(first).find("95% CI"), std::string::npos);

  // Again without --resume: refused, nothing silently mixed.
  EXPECT_THROW(run_job(options()), InputError);
  // With --resume and more repeats: the four stay as they were, two are added.
  auto more = options();
  more.resume = true;
  more.repeats = 6;
  const RunJobResult second = run_job(more);
  ASSERT_EQ(second.runs.size(), 6u);
  EXPECT_EQ(second.report.finished, 2);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(second.runs[i].id, first.runs[i].id);
    EXPECT_EQ(second.runs[i].finished_at, first.runs[i].finished_at);
    EXPECT_EQ(second.runs[i].attempts, 1);
  }
}

TEST_F(RunJobTest, FailuresAreCountedBesideTheStatistics) {
  auto o = options();
  o.assignments = {"lose_after=3"};
  o.repeats = 2;
  const RunJobResult result = run_job(o);
  EXPECT_EQ(result.statistics.ok, 0);
  EXPECT_EQ(result.statistics.failed, 2);
  EXPECT_EQ(result.statistics.by_outcome.at(target::Outcome::incomplete), 2);
  EXPECT_TRUE(to_json(result)["statistics"]["ate_rmse"].is_null());
  EXPECT_NE(format_summary(result).find("never scored"), std::string::npos);
}

TEST_F(RunJobTest, AssignmentsAreTypedByTheListing) {
  auto o = options();
  o.assignments = {"noise=abc"};
  EXPECT_THROW(run_job(o), InputError);
  o.assignments = {"nosuch=1"};
  EXPECT_THROW(run_job(o), InputError);
  const auto [name, value] = parse_assignment("lose_after=7", std::nullopt);
  EXPECT_EQ(name, "lose_after");
  EXPECT_EQ(std::get<std::int64_t>(value), 7);
  EXPECT_EQ(std::get<double>(parse_assignment("x=0.5", std::nullopt).second), 0.5);
  EXPECT_EQ(std::get<std::string>(parse_assignment("x=1; rm -rf ~", std::nullopt).second),
            "1; rm -rf ~");
  EXPECT_THROW(parse_assignment("=3", std::nullopt), InputError);
}

// `slamtune run --rectify-alpha A --gt-offset S --gt-max-diff S` on an ASL sequence: stvo is
// told the alpha, and every run is scored with the association (the truth is 7 ms after the
// frames: an offset of 7 ms within 5 ms pairs all 4 frames; without the offset none would pair).
TEST_F(RunJobTest, AnAslSequencesAlphaAndAssociationReachEveryRun) {
  const slamtune::testing::TinyAsl asl(6, 0.007);
  std::ofstream poses(asl.root() / "poses.txt");  // what fake_stvo "tracks"
  for (int i = 0; i < 6; ++i)
    poses << "1 0 0 " << 0.1 * i << " 0 1 0 " << 0.02 * i * i << " 0 0 1 " << 0.01 * i << "\n";
  poses.close();
  RunJobOptions o = options();
  o.sequence = asl.root();
  o.frames = "1:5";
  o.repeats = 2;
  o.sequence_options.rectify_alpha = 0.5;
  o.ground_truth_association.offset = 0.007;
  o.ground_truth_association.max_diff = 0.005;
  const RunJobResult result = run_job(o);
  EXPECT_DOUBLE_EQ(result.sequence.open_options.rectify_alpha, 0.5);
  EXPECT_DOUBLE_EQ(result.sequence.ground_truth_association.offset, 0.007);
  ASSERT_EQ(result.runs.size(), 2u);
  for (const auto& run : result.runs) {
    ASSERT_TRUE(run.result);
    ASSERT_EQ(run.result->outcome, target::Outcome::ok) << run.result->cause;
    EXPECT_DOUBLE_EQ(run.result->metrics.at("target_stats").at("rectify_alpha").get<double>(), 0.5);
    EXPECT_EQ(run.result->metrics.at("ate_n").get<std::size_t>(), 4u);
  }

  // On a KITTI sequence the alpha would change nothing: refused.
  RunJobOptions kitti = options();
  kitti.sequence_options.rectify_alpha = 0.5;
  try {
    run_job(kitti);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "--rectify-alpha");
    EXPECT_NE(std::string(e.what()).find("applies to ASL (EuRoC/TUM-VI) sequences only"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace slamtune::exec
