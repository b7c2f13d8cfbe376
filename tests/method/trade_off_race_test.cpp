// Accuracy non-inferior with a margin, speed superior (issue 34): the verdicts on hand-made
// sequences, and the calibration of the race on model targets with a real config x sequence
// structure, repeated over many independent worlds (each its own sequences' quirks and seeds).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>

#include "core/random.hpp"
#include "core/random_draw.hpp"
#include "method/validation_race.hpp"

namespace slamtune::method {
namespace {

TEST(AccuracyWithinMargin, VerdictsOnHandMadeSequences) {
  // log(ATE_default / ATE_config) per sequence; margin 10 %: log(1.1) = 0.0953.
  const std::vector<double> better(8, 0.2);
  EXPECT_EQ(accuracy_within_margin(better, 0.1, 0.05).verdict, AccuracyVerdict::better);
  // 5 % worse everywhere: not better, but inside the margin on all 8 (p = 2^-8).
  const std::vector<double> slightly_worse(8, -std::log(1.05));
  const auto within = accuracy_within_margin(slightly_worse, 0.1, 0.05);
  EXPECT_EQ(within.verdict, AccuracyVerdict::not_worse);
  EXPECT_NEAR(within.within_margin.p_greater, 1.0 / 256.0, 1e-12);
  EXPECT_NEAR(within.superiority.p_less, 1.0 / 256.0, 1e-12);
  // 20 % worse everywhere: beyond the margin.
  const std::vector<double> worse(8, -std::log(1.2));
  EXPECT_EQ(accuracy_within_margin(worse, 0.1, 0.05).verdict, AccuracyVerdict::worse);
  // 5 % worse on half, 20 % worse on the other half: the shifted values change sign, with the
  // larger magnitudes below zero: neither shown at 8 sequences.
  std::vector<double> mixed;
  for (int s = 0; s < 8; ++s) mixed.push_back(s % 2 == 0 ? -std::log(1.05) : -std::log(1.2));
  EXPECT_EQ(accuracy_within_margin(mixed, 0.1, 0.05).verdict, AccuracyVerdict::inconclusive);
  // Two sequences cannot show anything at 5 % (the smallest p is 1/4).
  EXPECT_EQ(accuracy_within_margin(std::vector<double>(2, 0.0), 0.1, 0.05).verdict,
            AccuracyVerdict::inconclusive);
  // A failure of the config on a sequence (d = -inf) is worse than any margin allows there.
  auto failed = slightly_worse;
  failed[0] = -std::numeric_limits<double>::infinity();
  EXPECT_GT(accuracy_within_margin(failed, 0.1, 0.05).within_margin.p_greater, 1.0 / 256.0);
  EXPECT_THROW(accuracy_within_margin(better, 0.0, 0.05), std::invalid_argument);
  EXPECT_THROW(accuracy_within_margin(better, 1.0, 0.05), std::invalid_argument);
}

TEST(SpeedupOverSequences, GeometricMeanWithAnInterval) {
  // Twice as fast on average: log ratios log 2 +- a spread.
  std::vector<double> e;
  for (int s = 0; s < 8; ++s) e.push_back(std::log(2.0) + (s % 2 == 0 ? 0.1 : -0.1));
  const auto s = speedup_over_sequences(e);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->speedup, 2.0, 1e-12);
  EXPECT_LT(s->lower, 2.0);
  EXPECT_GT(s->upper, 2.0);
  EXPECT_GT(s->lower, 1.8);
  EXPECT_NEAR(s->test.p_greater, 1.0 / 256.0, 1e-12);
  // A sequence without a cost: no speed-up to state.
  e[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(speedup_over_sequences(e));
}

// The model: log ATE(config, sequence, seed) = log f_config + interaction z(config, sequence)
// + shared z(sequence, seed) + own z(config, sequence, seed); log cost likewise with its own
// (smaller) noise. z(config, sequence) is how the config suits the sequence, drawn anew in each
// world; the shared noise is what common seeds cancel.
struct TradeOffModel {
  double accuracy_factor = 1.0;  // the candidates' ATE over the default's, the truth
  double speed_factor = 2.0;     // the default's cost over the candidates'
  double interaction = 0.03;
  double shared = 0.3;
  double own = 0.1;
  double cost_noise = 0.05;
};

// Twelve validation sequences: with 3 candidates (Holm) over 3 looks (Bonferroni) a claim needs
// p < 0.05 / 9 = 0.0056, which 8 sequences reach only when all 8 are inside the margin; 12
// leave room for a sequence or two on the wrong side.
constexpr int kSequences = 12;

studyfile::ValidateStep race_step() {
  studyfile::ValidateStep step;
  for (int s = 0; s < kSequences; ++s) step.sequences.push_back(fmt::format("v{}", s));
  step.candidates = 3;
  step.min_repeats = 4;
  step.max_repeats = 12;
  step.repeats_step = 4;
  return step;
}

FinishedRuns model_runs(const TradeOffModel& m, std::uint64_t world, int config) {
  const bool is_default = config == 0;
  const double log_factor = is_default ? 0.0 : std::log(m.accuracy_factor);
  const double log_cost = is_default ? 0.0 : -std::log(m.speed_factor);
  FinishedRuns out;
  // One normal draw from one engine: a shared std::normal_distribution would hand a value
  // cached from another engine's draw, and the seed's noise would no longer be common.
  const auto z = [](Rng& rng) { return draw_normal(rng); };
  for (int s = 0; s < kSequences; ++s) {
    Rng suits(derive_seed(world, static_cast<std::uint64_t>(1000 * config + s)));
    const double quirk = m.interaction * z(suits);
    const double cost_quirk = m.interaction * z(suits);
    for (int r = 0; r < 12; ++r) {
      Rng shared(derive_seed(world ^ 0x5eedULL, static_cast<std::uint64_t>(100 * s + r)));
      Rng own(
          derive_seed(world ^ 0x0d0ULL, static_cast<std::uint64_t>(100000 * config + 100 * s + r)));
      const double ate = std::exp(log_factor + quirk + m.shared * z(shared) + m.own * z(own));
      const double cost = 0.02 * std::exp(log_cost + cost_quirk + m.cost_noise * z(own));
      out[{fmt::format("v{}", s), r}] = {ate, fmt::format("{:a}", ate), cost};
    }
  }
  return out;
}

struct Calls {
  std::size_t candidates = 0;
  std::size_t not_worse_or_better = 0;  // candidates called so
  std::size_t races_with_a_call = 0;    // races where any candidate was
  std::size_t survived = 0;             // candidates shown not worse and faster
};

Calls race_worlds(const TradeOffModel& m, std::uint64_t worlds) {
  Calls calls;
  const auto step = race_step();
  for (std::uint64_t w = 1; w <= worlds; ++w) {
    const auto world = derive_seed(w, 0x34);
    const auto def = model_runs(m, world, 0);
    std::vector<FinishedRuns> candidates;
    for (int c = 1; c <= 3; ++c) candidates.push_back(model_runs(m, world, c));
    const auto outcome = decide_trade_off_race(step, 0.1, def, candidates, {true, true, true});
    EXPECT_TRUE(outcome.finished);
    bool any = false;
    for (const auto& c : outcome.candidates) {
      ++calls.candidates;
      const bool called =
          c.accuracy == AccuracyVerdict::better || c.accuracy == AccuracyVerdict::not_worse;
      calls.not_worse_or_better += called;
      calls.survived += c.state == RaceState::survived;
      any = any || called;
    }
    calls.races_with_a_call += any;
  }
  return calls;
}

constexpr std::uint64_t kWorlds = 200;

// A config truly 20 % worse is beyond a 10 % margin: called not worse (or better) in at most
// 5 % of races, counting a race as wrong when any of its three such candidates is.
TEST(TradeOffRace, ATrulyTwentyPercentWorseConfigIsRarelyCalledNotWorse) {
  TradeOffModel m;
  m.accuracy_factor = 1.2;
  const auto calls = race_worlds(m, kWorlds);
  std::cout << "[ figures  ] truly 20 % worse, 10 % margin: a candidate called not worse in "
            << calls.races_with_a_call << " of " << kWorlds << " races ("
            << calls.not_worse_or_better << " of " << calls.candidates << " candidates)\n";
  EXPECT_LE(calls.races_with_a_call, kWorlds / 20);
}

// A config truly as accurate (and twice as fast) is shown not worse within 10 % in >= 80 %.
TEST(TradeOffRace, ATrulyEqualConfigIsCalledNotWorse) {
  TradeOffModel m;
  m.accuracy_factor = 1.0;
  const auto calls = race_worlds(m, kWorlds);
  std::cout << "[ figures  ] truly equal, 10 % margin: called not worse in "
            << calls.not_worse_or_better << " of " << calls.candidates
            << " candidates; survived (not worse and faster) " << calls.survived << "\n";
  EXPECT_GE(calls.not_worse_or_better * 10, calls.candidates * 8);
  EXPECT_GE(calls.survived * 10, calls.candidates * 8);
}

// Exactly at the margin (10 % worse) the claim is false: called in <= alpha of candidates.
TEST(TradeOffRace, AConfigExactlyAtTheMarginIsCalledNotWorseAtMostAlphaOfTheTime) {
  TradeOffModel m;
  m.accuracy_factor = 1.1;
  const auto calls = race_worlds(m, kWorlds);
  std::cout << "[ figures  ] exactly 10 % worse: called not worse in " << calls.not_worse_or_better
            << " of " << calls.candidates << " candidates\n";
  EXPECT_LE(calls.not_worse_or_better * 20, calls.candidates);
}

// The race on one world, decision by decision: a failed run is out, a slower one never
// survives, a twice-as-fast equal one survives, and the race stops asking for runs once every
// claim is decided.
TEST(TradeOffRace, DecidesEachClaim) {
  const auto step = race_step();
  TradeOffModel equal;
  TradeOffModel slower;
  slower.speed_factor = 0.5;
  const auto world = derive_seed(99, 1);
  const auto def = model_runs(equal, world, 0);
  auto crashing = model_runs(equal, world, 3);
  crashing[{"v2", 1}].ate.reset();
  const auto outcome = decide_trade_off_race(
      step, 0.1, def, {model_runs(equal, world, 1), model_runs(slower, world, 2), crashing},
      {true, true, true});
  ASSERT_TRUE(outcome.finished);
  EXPECT_EQ(outcome.candidates[0].state, RaceState::survived);
  EXPECT_EQ(outcome.candidates[0].speed, SpeedState::faster);
  ASSERT_TRUE(outcome.candidates[0].speedup);
  EXPECT_GT(outcome.candidates[0].speedup->speedup, 1.8);
  EXPECT_LT(outcome.candidates[0].speedup->speedup, 2.2);
  EXPECT_NE(outcome.candidates[1].state, RaceState::survived);
  EXPECT_EQ(outcome.candidates[1].speed, SpeedState::slower);
  EXPECT_EQ(outcome.candidates[2].state, RaceState::failed);
  // Runs missing: two seeds of the candidate per sequence. The race waits for the first
  // look's four (its first two were not copies) and decides nothing yet.
  FinishedRuns partial;
  for (const auto& [key, run] : model_runs(equal, world, 1)) {
    if (key.second < 2) partial[key] = run;
  }
  const auto waiting = decide_trade_off_race(step, 0.1, def, {partial}, {true});
  EXPECT_FALSE(waiting.finished);
  EXPECT_EQ(waiting.next_repeats, 4u);
  ASSERT_EQ(waiting.repeats_needed.size(), 2u);
  EXPECT_EQ(waiting.repeats_needed[1], std::vector<std::size_t>(kSequences, 4));
  EXPECT_EQ(waiting.candidates[0].state, RaceState::undecided);
  EXPECT_THROW(decide_trade_off_race(step, 1.5, def, {}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace slamtune::method
