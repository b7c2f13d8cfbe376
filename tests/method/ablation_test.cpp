// Ablation on a model target whose 5 changed parameters include exactly 2 that matter: the
// path must find those 2 first and mark the other 3 as passengers in >= 95 % of 40 seeds, and
// cost no more configs than the naive all-subsets count (2^5 = 32).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <random>
#include <set>

#include "core/random.hpp"
#include "method/ablation_path.hpp"

namespace slamtune::method {
namespace {

const std::vector<std::string> kSequences = {"s1", "s2", "s3"};
constexpr std::size_t kSeeds = 5;

// ATE = scale x 0.8^(changed p1) x 0.8^(changed p2) x exp(0.3 z_seed + 0.05 z_own): p1 and p2
// each cut the error by 20 %; p3, p4, p5 change nothing but the run's own chaos.
RaceRuns model_runs(const Config& config, std::uint64_t seed) {
  RaceRuns runs;
  double factor = 1.0;
  for (const char* name : {"p1", "p2"}) {
    if (config.contains(name)) factor *= 0.8;
  }
  std::normal_distribution<double> normal(0.0, 1.0);
  for (std::size_t s = 0; s < kSequences.size(); ++s) {
    for (std::size_t r = 0; r < kSeeds; ++r) {
      Rng shared(derive_seed(seed, 100 * s + r));
      Rng own(derive_seed(seed ^ std::hash<std::string>{}(config_key(config)), 100 * s + r));
      const double scale = 0.1 * static_cast<double>(s + 1);
      runs[{kSequences[s], static_cast<std::int64_t>(r)}] =
          scale * factor * std::exp(0.3 * normal(shared) + 0.05 * normal(own));
    }
  }
  return runs;
}

TEST(Ablation, FindsTheTwoChangesThatMatterAndMarksTheOthersPassengers) {
  const Config target = {{"p1", 1.0}, {"p2", 2.0}, {"p3", 3.0}, {"p4", 4.0}, {"p5", 5.0}};
  std::size_t right = 0;
  constexpr std::uint64_t kTrials = 40;
  for (std::uint64_t seed = 1; seed <= kTrials; ++seed) {
    std::map<std::string, RaceRuns> runs;
    AblationPath path;
    for (int round = 0; round < 100; ++round) {
      path = decide_ablation({}, target, kSequences, kSeeds, 0.05, runs);
      if (path.finished) break;
      for (const auto& c : path.to_run) runs[config_key(c)] = model_runs(c, seed);
    }
    ASSERT_TRUE(path.finished);
    ASSERT_EQ(path.stages.size(), 5u);
    // Source + 5 + 4 + 3 + 2 + 1 candidates + the config without passengers.
    EXPECT_LE(runs.size(), 17u);
    EXPECT_LE(runs.size(), 32u);  // never more than all subsets
    std::set<std::string> carriers;
    for (const auto& stage : path.stages) {
      if (!stage.passenger) carriers.insert(stage.parameter);
    }
    const bool first_two =
        std::set<std::string>{path.stages[0].parameter, path.stages[1].parameter} ==
        std::set<std::string>{"p1", "p2"};
    if (carriers == std::set<std::string>{"p1", "p2"} && first_two) ++right;
    // Without its passengers the config keeps the gain: p1 and p2 are all it needs.
    ASSERT_TRUE(path.without_passengers_vs_target);
    if (carriers == std::set<std::string>{"p1", "p2"}) {
      EXPECT_LT(std::fabs(path.without_passengers_vs_target->reduction_percent), 5.0);
    }
  }
  std::cout << "[ figures  ] the 2 carriers found and 3 passengers marked in " << right << " of "
            << kTrials << "\n";
  EXPECT_GE(right, 38u);  // >= 95 %
}

TEST(Ablation, AStageNeedsTheRunsOfEveryCandidateAndTheSourceFirst) {
  const Config target = {{"p1", 1.0}, {"p3", 3.0}};
  std::map<std::string, RaceRuns> runs;
  auto path = decide_ablation({}, target, kSequences, kSeeds, 0.05, runs);
  ASSERT_EQ(path.to_run.size(), 1u);
  EXPECT_TRUE(path.to_run[0].empty());  // the source (the default)
  runs[config_key({})] = model_runs({}, 3);
  path = decide_ablation({}, target, kSequences, kSeeds, 0.05, runs);
  EXPECT_EQ(path.to_run.size(), 2u);  // both single changes
  EXPECT_FALSE(path.finished);
}

}  // namespace
}  // namespace slamtune::method
