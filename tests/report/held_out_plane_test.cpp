// The held-out plane of a study that trades accuracy for speed (issue 34): the raced candidates
// on the validation sequences and the recommended config on each test sequence, in ratios to
// the default's, drawn beside the training front.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "../method/trade_off_study.hpp"
#include "method/recommendation.hpp"
#include "report/pareto_report.hpp"
#include "report_test_files.hpp"

namespace slamtune::report {
namespace {

TEST(HeldOutPlane, DrawsTheRacedCandidatesAndTheRecommendedConfigOnEachTestSequence) {
  const auto study = method::testing::run_trade_off_study(
      method::testing::study_text(", margin: 10%, prefer: speed"));
  const auto rec = method::recommend(study.file, study.results);
  ASSERT_TRUE(rec.use_config) << rec.reason;
  const auto dir = testing::per_test_dir("held_out_plane");
  std::filesystem::create_directories(dir);
  const auto section = accuracy_speed_section(study.file, study.results, FigureFiles{dir, true});
  ASSERT_TRUE(section);
  ASSERT_EQ(section->figures.size(), 3u);  // the training front, the hypervolume, held out
  EXPECT_GT(testing::inked(dir / "pareto-held-out.png"), 2000);
  bool said = false;
  for (const auto& p : section->paragraphs)
    said = said || p.find("below 1 + margin (1.1)") != std::string::npos;
  EXPECT_TRUE(said);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace slamtune::report
