// "As accurate, but faster" through the whole pipeline (issue 34): a study with a speed
// objective selects the trained front, races its spread for non-inferiority within the margin
// and for speed on validation sequences, tests the survivor on held-out sequences and
// recommends it with a speed-up and its interval; `prefer` chooses among the survivors, and a
// study where the default is already the fastest accurate config keeps the default.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "core/input_error.hpp"
#include "method/pipeline.hpp"
#include "method/recommendation.hpp"
#include "method/study_results.hpp"
#include "trade_off_study.hpp"

namespace slamtune::method {
namespace {

using ::testing::HasSubstr;

using testing::a_of;
using testing::kTest;
using testing::run_trade_off_study;
using testing::study_text;

TEST(TradeOffStudy, RecommendsAFasterConfigWithinTheMarginAndSaysHowMuchFaster) {
  const auto study = run_trade_off_study(study_text(", margin: 10%, prefer: speed"));
  // The selection is the trained front, not its most accurate end: it reaches past a = 1.
  ASSERT_TRUE(study.results.selection);
  double largest_a = 0.0;
  for (const auto& s : *study.results.selection) {
    EXPECT_EQ(s.objectives.size(), 2u);
    largest_a = std::max(largest_a, a_of(s.config));
  }
  EXPECT_GT(largest_a, 1.29) << "the front's fast end is selected too";

  ASSERT_EQ(study.results.validations.size(), 1u);
  const auto& validation = study.results.validations[0];
  ASSERT_TRUE(validation.trade_off);
  ASSERT_EQ(validation.trade_off->candidates.size(), validation.candidates.size());
  std::size_t survived = 0;
  for (std::size_t i = 0; i < validation.candidates.size(); ++i) {
    const double a = a_of(validation.candidates[i].config.config);
    const auto& c = validation.trade_off->candidates[i];
    // The model's truth: survival exactly for the faster configs within the margin (with a
    // little room around both edges, where the per-sequence noise decides).
    if (a > 1.03 && a < 1.25) {
      EXPECT_EQ(c.state, RaceState::survived) << "a = " << a;
    }
    if (a < 0.98 || a > 1.33) {
      EXPECT_NE(c.state, RaceState::survived) << "a = " << a;
    }
    if (c.state == RaceState::survived) {
      ++survived;
      ASSERT_TRUE(c.speedup);
      EXPECT_NEAR(c.speedup->speedup, a, 1e-9);  // CPU time 2 / a: the speed-up is a exactly
    }
  }
  ASSERT_GE(survived, 1u) << study.log;
  EXPECT_THAT(study.log, HasSubstr("a survivor is as accurate within 10 %"));

  const auto rec = recommend(study.file, study.results);
  ASSERT_TRUE(rec.candidate);
  EXPECT_TRUE(rec.use_config) << rec.reason;
  ASSERT_TRUE(rec.prefer);
  EXPECT_EQ(*rec.prefer, Prefer::speed);
  ASSERT_TRUE(rec.trade_off);
  ASSERT_EQ(rec.trade_off->sequences.size(), 3u);
  const double a = a_of(rec.candidate->config);
  ASSERT_TRUE(rec.trade_off->speedup);
  EXPECT_NEAR(rec.trade_off->speedup->speedup, a, 1e-9);
  for (const auto& t : rec.trade_off->sequences) {
    EXPECT_EQ(t.pairs, 8u);
    EXPECT_NE(t.verdict, AccuracyVerdict::worse);
    // The same seeds on both sides share the noise: the error ratio is the model's exactly.
    EXPECT_NEAR(t.error_ratio, (0.5 + 0.2 * (a - 0.7) * (a - 0.7)) / 0.518, 1e-9);
  }
  EXPECT_THAT(rec.reason, HasSubstr("speed preferred"));
  const auto json = recommendation_json(rec);
  EXPECT_EQ(json["recommendation"], "config");
  EXPECT_EQ(json["prefer"], "speed");
  EXPECT_EQ(json["speed_metric"], "cpu_seconds_per_frame");
  EXPECT_NEAR(json["speedup"].get<double>(), a, 1e-9);
  ASSERT_EQ(json["speedup_ci"].size(), 2u);
  ASSERT_EQ(json["test"].size(), 3u);
  EXPECT_TRUE(json["test"][0].contains("verdict"));
  EXPECT_TRUE(json["test"][0].contains("speedup_ci"));

  // Preferring accuracy picks the survivor closest to the default's accuracy: the slowest
  // survivor (accuracy falls as a grows past 0.7), never a faster one than speed's pick.
  const auto accurate = recommend(study.file, study.results, 0.05, Prefer::accuracy);
  ASSERT_TRUE(accurate.candidate);
  EXPECT_LE(a_of(accurate.candidate->config), a);
  if (survived > 1) {
    EXPECT_LT(a_of(accurate.candidate->config), a);
  }
}

TEST(TradeOffStudy, KeepsTheDefaultWhenNothingFasterIsAccurateEnough) {
  // The default a = 2 is the fastest config there is: every other is slower, so none can be
  // "as accurate, but faster", however much more accurate.
  const auto study = run_trade_off_study(study_text(", margin: 5%", "2.0"), 2.0);
  const auto rec = recommend(study.file, study.results);
  EXPECT_FALSE(rec.use_config) << rec.reason;
  EXPECT_THAT(rec.reason, HasSubstr("keep the default"));
}

TEST(TradeOffStudy, TheFrontIsTakenAmongConfigsThatPassEq41WhenTheSelectStepAsks) {
  // A default at a = 1.3 (ATE 0.572): the configs nearer a = 0.7 are more accurate and can pass.
  auto text = study_text(", margin: 10%", "1.3");
  text.replace(text.find("  - select: {}"), 14, "  - select: {require_eq_4_1: true}");
  const auto study = run_trade_off_study(text, 1.3);
  ASSERT_TRUE(study.results.selection);
  ASSERT_FALSE(study.results.selection->empty()) << study.log;
  for (const auto& s : *study.results.selection) {
    EXPECT_TRUE(s.passed) << s.key;
    // Below the default's interval means more accurate than a = 1.3: nearer 0.7, so slower.
    EXPECT_LT(a_of(s.config), 1.3) << s.key;
  }
  EXPECT_THAT(study.log, HasSubstr("among the configs that pass eq. 4.1"));
  // With one objective eq. 4.1 always applies: the key is refused there.
  const std::string one = R"(study: s
target: {kind: stvo}
sequences: {train: /data/train}
space:
  a: {type: float, default: 1.0, min: 0.5, max: 2.0}
steps:
  - baseline: {sequences: [train], repeats: 2}
  - train: {name: rs, sequences: [train], optimizer: {kind: random}, budget: {runs: 4}}
  - select: {require_eq_4_1: true}
)";
  try {
    studyfile::parse_study_file(one, "/tmp/one.yaml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/tmp/one.yaml:9:"));
    EXPECT_THAT(e.what(), HasSubstr("with one, eq. 4.1 always applies"));
  }
}

TEST(TradeOffStudy, PreferOnAStudyThatTradesNothingIsRefused) {
  // Without a speed objective the race is on accuracy alone, so --prefer has nothing to choose.
  auto text = study_text("");
  text.replace(text.find("  - {metric: cpu_seconds_per_frame}\n"),
               std::string("  - {metric: cpu_seconds_per_frame}\n").size(),
               "  - {metric: peak_memory_mb}\n");
  const auto file = studyfile::parse_study_file(text, "/tmp/fast.yaml");
  EXPECT_FALSE(trade_off_speed(file));
  StudyResults results;
  ValidationResult v;
  v.name = "validate";
  v.done = true;
  v.default_trial = 1;
  results.validations.push_back(v);
  try {
    recommend(file, results, 0.05, Prefer::speed);
    FAIL() << "--prefer accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--prefer chooses between configs that trade accuracy"));
  }
}

}  // namespace
}  // namespace slamtune::method
