// The noise-aware incumbent: configs pooled over their runs, challengers confirmed by re-runs
// before they take over, and the gain of that on a noisy function over many seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "core/random_draw.hpp"
#include "core/significance.hpp"
#include "core/statistics.hpp"
#include "optim/benchmark_functions.hpp"
#include "optim/bohb.hpp"
#include "optim/hyperband.hpp"
#include "optim/random_search.hpp"
#include "optim/tpe.hpp"

namespace slamtune::optim {
namespace {

SearchSpace ten_values() {
  return SearchSpace({Parameter::range("k", ParamType::kInt, 0, 9)});
}

std::unique_ptr<Optimizer> random_confirming(int runs, SearchSpace space = ten_values()) {
  auto o = std::make_unique<RandomSearch>(std::move(space), 3);
  o->set_confirmation_runs(runs);
  return o;
}

TrialRequest ask_one(Optimizer& o) {
  const auto r = o.ask(1);
  EXPECT_EQ(r.size(), 1u);
  return r.at(0);
}

// The next request, which must re-run `config` with `repeats` more runs.
TrialRequest ask_rerun(Optimizer& o, const Config& config, int repeats) {
  const auto r = ask_one(o);
  EXPECT_TRUE(r.confirms);
  EXPECT_EQ(r.config, config);
  EXPECT_EQ(r.fidelity.repeats, repeats);
  return r;
}

TEST(Incumbent, AChallengerIsRacedInDoublingStagesBeforeItTakesOver) {
  auto o = random_confirming(4);
  // A first config: the incumbent on its one run, raced to 4 runs in stages of 1 and 2.
  const auto a = ask_one(*o);
  EXPECT_FALSE(a.confirms);
  o->tell(a.id, Outcome::success(0.5));
  EXPECT_EQ(o->incumbent()->config, a.config);
  const auto a2 = ask_rerun(*o, a.config, 1);
  EXPECT_EQ(a2.group, -1);
  o->tell(a2.id, Outcome::success(0.8));
  const auto a3 = ask_rerun(*o, a.config, 2);
  o->tell(a3.id, Outcome::success(0.7));
  EXPECT_EQ(o->incumbent()->runs, 4);
  EXPECT_DOUBLE_EQ(o->incumbent()->mean(), (0.5 + 0.8 + 2 * 0.7) / 4);

  // B beats A's mean on its one run, then falls behind after one more: the race stops there.
  const auto b = ask_one(*o);
  EXPECT_FALSE(b.confirms);
  o->tell(b.id, Outcome::success(0.6));
  EXPECT_EQ(o->incumbent()->config, a.config);  // a challenger is not the incumbent yet
  EXPECT_EQ(o->best()->request.id, a.id);       // the lowest single value is A's first run
  const auto b2 = ask_rerun(*o, b.config, 1);
  o->tell(b2.id, Outcome::success(0.9));
  EXPECT_EQ(o->estimates().at(1.0).at(config_key(b.config)).runs, 2);

  // C stays ahead through both stages and takes over.
  const auto c = ask_one(*o);
  EXPECT_FALSE(c.confirms);
  o->tell(c.id, Outcome::success(0.62));
  const auto c2 = ask_rerun(*o, c.config, 1);
  o->tell(c2.id, Outcome::success(0.64));
  EXPECT_EQ(o->incumbent()->config, a.config);
  const auto c3 = ask_rerun(*o, c.config, 2);
  o->tell(c3.id, Outcome::success(0.66));
  EXPECT_EQ(o->incumbent()->config, c.config);
  EXPECT_DOUBLE_EQ(o->incumbent()->mean(), (0.62 + 0.64 + 2 * 0.66) / 4);

  // Worse than the incumbent, or failed: no re-run.
  const auto d = ask_one(*o);
  o->tell(d.id, Outcome::success(0.9));
  const auto e = ask_one(*o);
  EXPECT_FALSE(e.confirms);
  o->tell(e.id, Outcome::failure("crash"));
  const auto f_g = o->ask(2);
  ASSERT_EQ(f_g.size(), 2u);
  EXPECT_FALSE(f_g[0].confirms);
  EXPECT_FALSE(f_g[1].confirms);

  // Two challengers in one batch are both raced, in the order they were told.
  o->tell(f_g[0].id, Outcome::success(0.1));
  o->tell(f_g[1].id, Outcome::success(0.2));
  const auto confirm = o->ask(3);
  ASSERT_EQ(confirm.size(), 3u);
  EXPECT_TRUE(confirm[0].confirms);
  EXPECT_EQ(confirm[0].config, f_g[0].config);
  EXPECT_TRUE(confirm[1].confirms);
  EXPECT_EQ(confirm[1].config, f_g[1].config);
  EXPECT_FALSE(confirm[2].confirms);  // the rest of the batch is the search's own
  // A config whose confirming run fails is never the incumbent.
  o->tell(confirm[0].id, Outcome::failure("lost track"));
  o->tell(confirm[1].id, Outcome::success(0.3));
  o->tell(confirm[2].id, Outcome::success(5.0));
  const auto g3 = ask_rerun(*o, f_g[1].config, 2);
  o->tell(g3.id, Outcome::success(0.35));
  EXPECT_EQ(o->incumbent()->config, f_g[1].config);
  EXPECT_DOUBLE_EQ(o->incumbent()->mean(), (0.2 + 0.3 + 2 * 0.35) / 4);
  EXPECT_EQ(o->best()->request.id, f_g[0].id);  // 0.1, the failed config's lucky run
  const auto& failed = o->estimates().at(1.0).at(config_key(f_g[0].config));
  EXPECT_TRUE(failed.failed);
  EXPECT_EQ(failed.runs, 1);
  EXPECT_FALSE(ask_one(*o).confirms);
}

TEST(Incumbent, WithoutConfirmationItIsTheLowestMeanOfAConfig) {
  auto o = std::make_unique<RandomSearch>(ten_values(), 3);
  const auto r = o->ask(3);
  o->tell(r[0].id, Outcome::success(0.4));
  o->tell(r[1].id, Outcome::success(0.3));
  o->tell(r[2].id, Outcome::failure());
  EXPECT_FALSE(o->ask(1)[0].confirms);
  EXPECT_EQ(o->incumbent()->config, r[1].config);
  EXPECT_EQ(o->incumbent()->runs, 1);
}

TEST(Incumbent, PendingConfirmationsKeepAFinishedSearchGoing) {
  // Two configs in all: the search is done after one ask of two.
  auto o = random_confirming(2, SearchSpace({Parameter::boolean("b")}));
  const auto both = o->ask(5);
  ASSERT_EQ(both.size(), 2u);
  EXPECT_FALSE(o->finished());  // outstanding trials may still need confirming
  o->tell(both[0].id, Outcome::success(1.0));
  o->tell(both[1].id, Outcome::success(0.5));
  EXPECT_FALSE(o->finished());
  const auto confirm = o->ask(5);
  ASSERT_EQ(confirm.size(), 2u);
  EXPECT_TRUE(confirm[0].confirms && confirm[1].confirms);
  EXPECT_EQ(confirm[0].fidelity.repeats, 1);
  EXPECT_FALSE(o->finished());
  EXPECT_TRUE(o->ask(1).empty());                 // waiting for the re-runs, nothing new to propose
  o->tell(confirm[0].id, Outcome::success(0.2));  // mean 0.6
  o->tell(confirm[1].id, Outcome::success(0.9));  // mean 0.7
  EXPECT_TRUE(o->finished());
  EXPECT_TRUE(o->ask(1).empty());
  EXPECT_EQ(o->incumbent()->config, both[0].config);
  EXPECT_DOUBLE_EQ(o->incumbent()->mean(), 0.6);
}

TEST(Incumbent, HyperbandHandsOutOnlyConfigsOfItsTopRung) {
  // Repeats resource, R = 9: a lucky single run on rung 0 does not make an incumbent; the
  // configs evaluated with 9 repeats do, as Hyperband's answer is its last rung.
  HyperbandOptions options;
  options.max_resource = 9;
  options.resource = ResourceKind::kRepeats;
  Hyperband hb(branin().space, options, 5);
  EXPECT_EQ(hb.qualifying_runs(), 9);
  run_benchmark(hb, branin(), 1.0, 1e9, 11);
  ASSERT_TRUE(hb.finished());
  ASSERT_NE(hb.incumbent(), nullptr);
  EXPECT_GE(hb.incumbent()->runs, 9);
  for (const auto& [key, e] : hb.estimates().at(1.0)) {
    if (e.runs >= 9) {
      EXPECT_LE(hb.incumbent()->mean(), e.mean());
    }
  }
  HyperbandOptions frames = options;
  frames.resource = ResourceKind::kFrames;
  EXPECT_EQ(Hyperband(branin().space, frames, 5).qualifying_runs(), 1);
}

// Noise as SLAM has it: configs near a tracking failure are not only worse on average but far
// more variable, so the lowest single run of a study is usually a lucky run of an unstable
// config. Mean (x - 0.25)^2 + (y - 0.5)^2, noise sd 0.02 + 0.4 x: at x = 0.9 a config is 0.42
// worse than the best, yet one run in eight is below the best config's mean.
double stable_mean(const Config& c) {
  const double x = std::get<double>(c.at("x"));
  const double y = std::get<double>(c.at("y"));
  return (x - 0.25) * (x - 0.25) + (y - 0.5) * (y - 0.5);
}

// True regret (mean of the handed-out config minus the optimum 0) after `budget` runs.
double incumbent_regret(Optimizer& o, std::uint64_t noise_seed, int budget) {
  Rng noise(noise_seed);
  int runs = 0;
  while (runs < budget && !o.finished()) {
    for (const auto& r : o.ask(1)) {
      const double sd = 0.02 + 0.4 * std::get<double>(r.config.at("x"));
      double sum = 0.0;
      for (int k = 0; k < r.fidelity.repeats; ++k) {
        sum += stable_mean(r.config) + sd * draw_normal(noise);
      }
      o.tell(r.id, Outcome::success(sum / r.fidelity.repeats));
      runs += r.fidelity.repeats;
    }
  }
  return stable_mean(o.incumbent()->config);
}

// 40 seeds, 200 runs each; the margin asked (3 standard errors and one-sided p < 1e-3) is far
// beyond the seed-to-seed spread. Measured: random 0.28 -> 0.051 (8 SE), BOHB 0.16 -> 0.052
// (4 SE).
TEST(Incumbent, ConfirmationHandsOutStableConfigsUnderHeteroscedasticNoise) {
  constexpr int kConfirm = 8;
  constexpr int kSeeds = 40;
  const SearchSpace space({Parameter::range("x", ParamType::kFloat, 0, 1),
                           Parameter::range("y", ParamType::kFloat, 0, 1)});
  BohbOptions bohb;  // R = 1: model-based search, one run per new config
  bohb.hyperband.max_resource = 1;
  bohb.hyperband.resource = ResourceKind::kRepeats;
  bohb.hyperband.iterations = 0;
  for (const bool model : {false, true}) {
    std::vector<double> plain;
    std::vector<double> confirmed;
    for (int seed = 0; seed < kSeeds; ++seed) {
      for (const int runs : {1, kConfirm}) {
        std::unique_ptr<Optimizer> o;
        if (model) {
          o = std::make_unique<Bohb>(space, bohb, 500 + static_cast<std::uint64_t>(seed));
        } else {
          o = std::make_unique<RandomSearch>(space, 500 + static_cast<std::uint64_t>(seed));
        }
        o->set_confirmation_runs(runs);
        const double regret = incumbent_regret(*o, 90 + static_cast<std::uint64_t>(seed), 200);
        (runs == 1 ? plain : confirmed).push_back(regret);
      }
    }
    const double se = std::sqrt(
        (std_sample(plain) * std_sample(plain) + std_sample(confirmed) * std_sample(confirmed)) /
        kSeeds);
    const double gap = mean(plain) - mean(confirmed);
    const auto welch = welch_t_test(confirmed, plain);
    std::printf("%s: lowest single run %.4f +- %.4f, confirmed (%d runs) %.4f +- %.4f, p %.2g\n",
                model ? "bohb" : "random", mean(plain), std_sample(plain), kConfirm,
                mean(confirmed), std_sample(confirmed), welch.p_value);
    EXPECT_GT(gap, 3.0 * se) << (model ? "bohb" : "random");
    EXPECT_LT(welch.p_value / 2, 1e-3) << (model ? "bohb" : "random");  // one-sided
  }
}

}  // namespace
}  // namespace slamtune::optim
