// Which survivor of a trade-off race to hand out under prefer, and the held-out verdicts and
// speed-ups on test sequences, with the JSON `recommend` gives them (issue 34).
#include "method/trade_off_recommendation.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace slamtune::method {
namespace {

TradeOffCandidate survivor(double mean_log_ratio, double speedup) {
  TradeOffCandidate c;
  c.state = RaceState::survived;
  c.mean_log_ratio = mean_log_ratio;
  Speedup s;
  s.speedup = speedup;
  c.speedup = s;
  return c;
}

TEST(TradeOffRecommendation, PreferPicksAmongTheSurvivors) {
  TradeOffOutcome race;
  race.candidates = {survivor(0.05, 1.5), survivor(-0.05, 3.0), survivor(0.2, 2.5),
                     survivor(0.25, 1.1), survivor(0.5, 10.0)};
  race.candidates[4].state = RaceState::worse_than_default;  // out: never picked
  // accuracy: the largest mean log ratio (0.25); speed: the largest speed-up (3.0); balanced:
  // the largest sum, 0.2 + log 2.5 = 1.116 against -0.05 + log 3 = 1.049 and 0.25 + log 1.1.
  EXPECT_EQ(pick_trade_off(race, Prefer::accuracy), 3u);
  EXPECT_EQ(pick_trade_off(race, Prefer::speed), 1u);
  EXPECT_EQ(pick_trade_off(race, Prefer::balanced), 2u);
  TradeOffOutcome none;
  none.candidates = {race.candidates[4]};
  EXPECT_FALSE(pick_trade_off(none, Prefer::speed));
}

// Runs on one sequence: ATE factor x noise(seed), cost = base cost / speed-up x its noise; the
// digest is the ATE's bits, so equal ATEs are copies.
FinishedRuns runs_on(const std::string& sequence, int repeats, double factor, double speedup,
                     const std::function<double(int)>& noise) {
  FinishedRuns out;
  for (int r = 0; r < repeats; ++r) {
    const double ate = factor * noise(r);
    const double cost = 0.02 / speedup * (1.0 + 0.01 * std::sin(5.0 * r + speedup));
    out[{sequence, r}] = {ate, fmt::format("{:a}", ate), cost};
  }
  return out;
}

const auto kNoise = [](int r) { return 1.0 + 0.2 * std::sin(1.0 + 3.0 * r); };
const auto kNone = [](int) { return 1.0; };

TEST(TradeOffRecommendation, VerdictOfATestSequence) {
  const auto def = runs_on("t", 8, 1.0, 1.0, kNoise);
  // 3 % worse on every seed: within 10 %, not better.
  auto t = trade_off_test_sequence("t", def, runs_on("t", 8, 1.03, 2.0, kNoise), 0.1);
  EXPECT_EQ(t.verdict, AccuracyVerdict::not_worse);
  EXPECT_EQ(t.pairs, 8u);
  EXPECT_NEAR(t.error_ratio, 1.03, 1e-12);
  ASSERT_TRUE(t.speedup);
  EXPECT_NEAR(t.speedup->speedup, 2.0, 0.01);
  EXPECT_LT(t.speedup->lower, t.speedup->speedup);
  EXPECT_GT(t.speedup->upper, t.speedup->speedup);
  EXPECT_EQ(trade_off_test_sequence("t", def, runs_on("t", 8, 0.8, 1.0, kNoise), 0.1).verdict,
            AccuracyVerdict::better);
  EXPECT_EQ(trade_off_test_sequence("t", def, runs_on("t", 8, 1.3, 1.0, kNoise), 0.1).verdict,
            AccuracyVerdict::worse);
  // The held-out test is Student-t's, as the single-objective one: by hand, d = {0.02, -0.01,
  // 0.03, 0} has mean 0.01 and standard error 0.0091287, so with t(0.95, 3) = 2.353363 the
  // one-sided lower bound is -0.011483, a reduction of -1.155 %: within a 10 % margin, not
  // better; within 1 % neither shown (upper bound +3.1 %): inconclusive.
  EXPECT_EQ(held_out_accuracy({0.02, -0.01, 0.03, 0.0}, 0.1), AccuracyVerdict::not_worse);
  EXPECT_EQ(held_out_accuracy({0.02, -0.01, 0.03, 0.0}, 0.01), AccuracyVerdict::inconclusive);
  // Two noisy seeds show nothing (t(0.95, 1) = 6.31); one shows nothing at all.
  EXPECT_EQ(held_out_accuracy({0.05, -0.08}, 0.1), AccuracyVerdict::inconclusive);
  EXPECT_EQ(held_out_accuracy({0.05}, 0.1), AccuracyVerdict::inconclusive);
  // 20 % worse on every seed, give or take 1 %: worse beyond the margin.
  EXPECT_EQ(held_out_accuracy({-0.18, -0.19, -0.17, -0.185}, 0.1), AccuracyVerdict::worse);
  // A failed run: worse, whatever the rest.
  auto failing = runs_on("t", 8, 0.8, 2.0, kNoise);
  failing[{"t", 3}].ate.reset();
  failing[{"t", 3}].digest.clear();
  const auto f = trade_off_test_sequence("t", def, failing, 0.1);
  EXPECT_EQ(f.verdict, AccuracyVerdict::worse);
  EXPECT_EQ(f.failures, 1u);
}

TEST(TradeOffRecommendation, ADeterministicSequenceIsDecidedByTheExactRatio) {
  const auto def = runs_on("t", 2, 1.0, 1.0, kNone);  // two copies
  const auto close = trade_off_test_sequence("t", def, runs_on("t", 2, 1.05, 3.0, kNone), 0.1);
  EXPECT_TRUE(close.deterministic);
  EXPECT_EQ(close.pairs, 1u);
  EXPECT_EQ(close.verdict, AccuracyVerdict::not_worse);
  EXPECT_EQ(trade_off_test_sequence("t", def, runs_on("t", 2, 1.2, 3.0, kNone), 0.1).verdict,
            AccuracyVerdict::worse);
  EXPECT_EQ(trade_off_test_sequence("t", def, runs_on("t", 2, 0.9, 3.0, kNone), 0.1).verdict,
            AccuracyVerdict::better);
  // Only the config deterministic: its one value meets each of the default's 8 runs.
  const auto mixed = trade_off_test_sequence("t", runs_on("t", 8, 1.0, 1.0, kNoise),
                                             runs_on("t", 2, 1.0, 3.0, kNone), 0.1);
  EXPECT_FALSE(mixed.deterministic);
  EXPECT_EQ(mixed.pairs, 8u);
}

TEST(TradeOffRecommendation, TestOverSequencesAndItsJson) {
  FinishedRuns def, cfg;
  for (const auto& [name, factor, speedup] :
       {std::tuple{"a", 1.02, 2.0}, std::tuple{"b", 0.9, 2.0}, std::tuple{"c", 1.04, 2.5}}) {
    def.merge(runs_on(name, 8, 1.0, 1.0, kNoise));
    cfg.merge(runs_on(name, 8, factor, speedup, kNoise));
  }
  const std::vector<std::string> sequences = {"a", "b", "c"};
  const auto test = trade_off_test(sequences, def, cfg, 0.1);
  ASSERT_EQ(test.sequences.size(), 3u);
  EXPECT_EQ(test.sequences[0].verdict, AccuracyVerdict::not_worse);
  EXPECT_EQ(test.sequences[1].verdict, AccuracyVerdict::better);
  EXPECT_EQ(test.sequences[2].verdict, AccuracyVerdict::not_worse);
  EXPECT_TRUE(test.recommendable);
  ASSERT_TRUE(test.speedup);
  // The sequences are the unit: the geometric mean of their speed-ups.
  EXPECT_NEAR(test.speedup->speedup, std::cbrt(2.0 * 2.0 * 2.5), 0.01);
  const auto j = trade_off_json(test, Prefer::speed);
  EXPECT_EQ(j["prefer"], "speed");
  EXPECT_TRUE(j["speedup"].is_number());
  ASSERT_EQ(j["speedup_ci"].size(), 2u);
  EXPECT_LE(j["speedup_ci"][0].get<double>(), j["speedup"].get<double>());
  EXPECT_GE(j["speedup_ci"][1].get<double>(), j["speedup"].get<double>());
  ASSERT_EQ(j["test"].size(), 3u);
  EXPECT_EQ(j["test"][1]["verdict"], "better");
  EXPECT_EQ(j["test"][0]["verdict"], "not_worse");
  EXPECT_EQ(j["test"][0]["speedup_ci"].size(), 2u);

  // Worse beyond the margin on one sequence: never recommended, and the reason says where.
  FinishedRuns worse = cfg;
  for (auto& [key, run] : worse) {
    if (key.first == "c") run.ate = *run.ate * 1.25;
  }
  const auto refused = trade_off_test(sequences, def, worse, 0.1);
  EXPECT_FALSE(refused.recommendable);
  EXPECT_NE(refused.reason.find("on c is worse"), std::string::npos) << refused.reason;
  EXPECT_FALSE(trade_off_json(refused, Prefer::speed)["recommendable"].get<bool>());
}

}  // namespace
}  // namespace slamtune::method
