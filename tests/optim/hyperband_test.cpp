// Hyperband (Li et al. 2018): the bracket table of the paper, successive halving as run, the
// resource as repeats/frames, parallel scheduling, failures.
#include "optim/hyperband.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <memory>
#include <set>

#include "optim/bohb.hpp"

namespace slamtune::optim {
namespace {

SearchSpace unit_square() {
  return SearchSpace({Parameter::range("x", ParamType::kFloat, 0, 1),
                      Parameter::range("y", ParamType::kFloat, 0, 1)});
}

double bowl(const Config& c) {
  const double x = std::get<double>(c.at("x")) - 0.3;
  const double y = std::get<double>(c.at("y")) - 0.6;
  return x * x + y * y;
}

TEST(Hyperband, BracketsForR81Eta3AreThePapersTable) {
  // Li et al. 2018, Table 1: n_i / r_i per bracket s.
  const std::map<int, std::vector<std::pair<std::size_t, double>>> paper = {
      {4, {{81, 1}, {27, 3}, {9, 9}, {3, 27}, {1, 81}}},
      {3, {{34, 3}, {11, 9}, {3, 27}, {1, 81}}},
      {2, {{15, 9}, {5, 27}, {1, 81}}},
      {1, {{8, 27}, {2, 81}}},
      {0, {{5, 81}}}};
  const auto brackets = hyperband_brackets(81, 3);
  ASSERT_EQ(brackets.size(), 5u);
  for (const auto& b : brackets) {
    const auto& expected = paper.at(b.s);
    ASSERT_EQ(b.rungs.size(), expected.size()) << "s=" << b.s;
    for (std::size_t i = 0; i < expected.size(); ++i) {
      EXPECT_EQ(b.rungs[i].configs, expected[i].first) << "s=" << b.s << " i=" << i;
      EXPECT_EQ(b.rungs[i].resource, expected[i].second) << "s=" << b.s << " i=" << i;
    }
    // The last rung keeps floor(n_s / eta): 1 only for s = 0 (5 configs at r = 81).
    EXPECT_EQ(b.rungs.back().keep, b.s == 0 ? 1u : 0u);
  }
  EXPECT_EQ(brackets.front().s, 4);
  EXPECT_EQ(hyperband_evaluations(brackets), 206u);
  // s_max = floor(log_eta R) also when R is not a power of eta.
  EXPECT_EQ(hyperband_brackets(80, 3).size(), 4u);
  EXPECT_EQ(hyperband_brackets(27, 3).size(), 4u);
  EXPECT_EQ(hyperband_brackets(1, 3).size(), 1u);
  EXPECT_THROW(hyperband_brackets(0.5, 3), std::invalid_argument);
  EXPECT_THROW(hyperband_brackets(81, 1), std::invalid_argument);
}

TEST(Hyperband, SequentialRunFollowsSuccessiveHalving) {
  HyperbandOptions o;
  o.max_resource = 81;
  o.resource = ResourceKind::kRepeats;
  Hyperband hb(unit_square(), o, 11);
  // (bracket, rung) -> requests
  std::map<std::pair<int, int>, std::vector<TrialRequest>> seen;
  while (!hb.finished()) {
    const auto batch = hb.ask(1);
    ASSERT_EQ(batch.size(), 1u) << "a sequential caller is never blocked";
    const auto& r = batch[0];
    EXPECT_EQ(r.fidelity.repeats, static_cast<int>(r.fidelity.resource));
    EXPECT_EQ(r.fidelity.frames_fraction, 1.0);
    seen[{r.group, r.stage}].push_back(r);
    hb.tell(r.id, Outcome::success(bowl(r.config)));
  }
  EXPECT_EQ(hb.trials().size(), 206u);
  const auto& plan = hb.brackets();
  for (std::size_t b = 0; b < plan.size(); ++b) {
    for (std::size_t i = 0; i < plan[b].rungs.size(); ++i) {
      const auto& got = seen[{static_cast<int>(b), static_cast<int>(i)}];
      ASSERT_EQ(got.size(), plan[b].rungs[i].configs) << "bracket " << b << " rung " << i;
      for (const auto& r : got) EXPECT_EQ(r.fidelity.resource, plan[b].rungs[i].resource);
      if (i == 0) continue;
      // The promoted configs are exactly the best floor(n_{i-1} / eta) of the rung before.
      auto before = seen[{static_cast<int>(b), static_cast<int>(i - 1)}];
      std::sort(before.begin(), before.end(), [](const TrialRequest& a, const TrialRequest& c) {
        return bowl(a.config) < bowl(c.config);
      });
      std::set<std::string> best;
      for (std::size_t k = 0; k < got.size(); ++k) best.insert(config_key(before[k].config));
      for (const auto& r : got) EXPECT_TRUE(best.contains(config_key(r.config)));
    }
  }
  // The incumbent is a config evaluated at the full resource.
  ASSERT_NE(hb.best(), nullptr);
  EXPECT_EQ(hb.best()->request.fidelity.resource, 81.0);
  EXPECT_TRUE(hb.ask(1).empty());
}

TEST(Hyperband, ParallelWorkersStartTheNextBracketWhileARungWaits) {
  HyperbandOptions o;
  o.max_resource = 81;
  Hyperband hb(unit_square(), o, 5);
  // Nothing told: every bracket's first rung can be handed out, 81 + 34 + 15 + 8 + 5.
  const auto all = hb.ask(1000);
  EXPECT_EQ(all.size(), 143u);
  EXPECT_TRUE(hb.ask(1).empty());
  EXPECT_FALSE(hb.finished());
  for (const auto& r : all) hb.tell(r.id, Outcome::success(bowl(r.config)));
  // Second rungs of brackets 0..3 (27 + 11 + 5 + 2); bracket 4 (s = 0) is done.
  EXPECT_EQ(hb.ask(1000).size(), 45u);
}

TEST(Hyperband, FailedConfigsAreNeverPromoted) {
  HyperbandOptions o;
  o.max_resource = 9;
  Hyperband hb(unit_square(), o, 8);
  std::size_t promoted_failures = 0;
  std::set<std::string> failed;
  while (!hb.finished()) {
    const auto batch = hb.ask(4);
    for (const auto& r : batch) {
      if (r.stage > 0 && failed.contains(config_key(r.config))) ++promoted_failures;
      // The left half of the square always fails.
      if (std::get<double>(r.config.at("x")) < 0.5) {
        failed.insert(config_key(r.config));
        hb.tell(r.id, Outcome::failure("crash"));
      } else {
        hb.tell(r.id, Outcome::success(bowl(r.config)));
      }
    }
  }
  EXPECT_FALSE(failed.empty());
  EXPECT_EQ(promoted_failures, 0u);
  ASSERT_NE(hb.best(), nullptr);
  EXPECT_GE(std::get<double>(hb.best()->request.config.at("x")), 0.5);
}

TEST(Hyperband, ResourceBecomesRepeatsFramesOrBoth) {
  HyperbandOptions o;
  o.max_resource = 81;
  o.resource = ResourceKind::kFrames;
  EXPECT_DOUBLE_EQ(fidelity_for(27, o).frames_fraction, 1.0 / 3);
  EXPECT_EQ(fidelity_for(27, o).repeats, 1);
  o.resource = ResourceKind::kRepeats;
  EXPECT_EQ(fidelity_for(27, o).repeats, 27);
  EXPECT_EQ(fidelity_for(27, o).frames_fraction, 1.0);
  o.resource = ResourceKind::kBoth;
  o.max_repeats = 3;  // the whole sequence at 27, then 2 and 3 repeats
  EXPECT_DOUBLE_EQ(fidelity_for(9, o).frames_fraction, 1.0 / 3);
  EXPECT_EQ(fidelity_for(9, o).repeats, 1);
  EXPECT_EQ(fidelity_for(27, o).frames_fraction, 1.0);
  EXPECT_EQ(fidelity_for(81, o).repeats, 3);
}

TEST(Bohb, UsesTheModelOnceABudgetHasEnoughObservations) {
  BohbOptions o;
  o.hyperband.max_resource = 9;
  o.hyperband.iterations = 3;
  Bohb bohb(unit_square(), o, 4);
  while (!bohb.finished()) {
    for (const auto& r : bohb.ask(1)) bohb.tell(r.id, Outcome::success(bowl(r.config)));
  }
  // Same brackets as Hyperband: 3 iterations of (9+3+1) + (5+1) + 3 = 22 trials.
  EXPECT_EQ(bohb.trials().size(), 66u);
  // 17 new configs per iteration; the first d + 3 = 5 observations are needed first, and
  // a third of the new configs stay random.
  EXPECT_GT(bohb.model_based(), 15u);
  EXPECT_LT(bohb.model_based(), 51u);
}

// R = 3, eta = 3: one iteration asks 3 configs at r = 1, promotes 1 to r = 3, and asks 2 more at
// r = 3, so 5 distinct configs. With d = 2 the model needs d + 3 = 5 observations of one fidelity.
TEST(Bohb, PoolsTheRungsOfTheRepeatsResourceIntoOneModel) {
  const auto first_ask_after_one_iteration = [](ResourceKind resource) {
    BohbOptions o;
    o.hyperband.max_resource = 3;
    o.hyperband.resource = resource;
    o.hyperband.iterations = 0;
    o.random_fraction = 0.0;  // every new config tries the model
    auto bohb = std::make_unique<Bohb>(unit_square(), o, 11);
    for (int k = 0; k < 6; ++k) {
      for (const auto& r : bohb->ask(1)) bohb->tell(r.id, Outcome::success(bowl(r.config)));
    }
    EXPECT_EQ(bohb->model_based(), 0u);
    const auto next = bohb->ask(1);
    EXPECT_EQ(next.size(), 1u);
    return bohb;
  };
  // Repeats: every rung estimates the same objective, so the 5 configs form one model.
  const auto pooled = first_ask_after_one_iteration(ResourceKind::kRepeats);
  EXPECT_EQ(pooled->model_based(), 1u);
  EXPECT_EQ(pooled->last_model_observations(), 5u);
  // Frames: a prefix is another objective; 3 observations at 1/3 and 3 at 1 are too few.
  const auto per_budget = first_ask_after_one_iteration(ResourceKind::kFrames);
  EXPECT_EQ(per_budget->model_based(), 0u);
  EXPECT_EQ(per_budget->last_model_observations(), 0u);
}

}  // namespace
}  // namespace slamtune::optim
