// Ablation on a model target whose 5 changed parameters include exactly 2 that matter: the
// path must find those 2 first and mark the other 3 as passengers in >= 95 % of 40 seeds, and
// cost no more configs than the naive all-subsets count (2^5 = 32).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <random>
#include <set>

#include "analysis/ablation_path.hpp"
#include "core/random.hpp"

namespace slamtune::analysis {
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

// Runs the path to its end on the model; `count` is the number of runs it asked for.
AblationPath run_path(const Config& target, std::uint64_t seed, bool racing, std::size_t& count) {
  std::map<std::string, RaceRuns> runs;
  AblationPath path;
  count = 0;
  for (int round = 0; round < 200; ++round) {
    path = decide_ablation({}, target, kSequences, kSeeds, 0.05, runs, racing);
    if (path.finished) break;
    for (const auto& request : path.to_run) {
      auto& stored = runs[config_key(request.config)];
      for (const auto& [key, ate] : model_runs(request.config, seed)) {
        if (key.second < static_cast<std::int64_t>(request.repeats) &&
            stored.emplace(key, ate).second)
          ++count;
      }
    }
  }
  return path;
}

TEST(Ablation, FindsTheTwoChangesThatMatterAndMarksTheOthersPassengers) {
  const Config target = {{"p1", 1.0}, {"p2", 2.0}, {"p3", 3.0}, {"p4", 4.0}, {"p5", 5.0}};
  std::size_t right_plain = 0, right_raced = 0, runs_plain = 0, runs_raced = 0;
  constexpr std::uint64_t kTrials = 40;
  for (std::uint64_t seed = 1; seed <= kTrials; ++seed) {
    for (const bool racing : {false, true}) {
      std::size_t count = 0;
      const AblationPath path = run_path(target, seed, racing, count);
      ASSERT_TRUE(path.finished);
      ASSERT_EQ(path.stages.size(), 5u);
      // Without racing: the source, 5 + 4 + 3 + 2 + 1 candidates and the config without
      // passengers, 3 sequences x 5 seeds each; never more than all 32 subsets would cost.
      if (!racing) {
        EXPECT_LE(count, 17u * 15u);
      }
      EXPECT_LE(count, 32u * 15u);
      (racing ? runs_raced : runs_plain) += count;
      std::set<std::string> carriers;
      for (const auto& stage : path.stages) {
        if (!stage.passenger) carriers.insert(stage.parameter);
      }
      const std::set<std::string> first_two = {path.stages[0].parameter, path.stages[1].parameter};
      const std::set<std::string> truth = {"p1", "p2"};
      if (carriers == truth && first_two == truth) ++(racing ? right_raced : right_plain);
      // Without its passengers the config keeps the gain: p1 and p2 are all it needs.
      ASSERT_TRUE(path.without_passengers_vs_target);
      if (carriers == truth) {
        EXPECT_LT(std::fabs(path.without_passengers_vs_target->reduction_percent), 5.0);
      }
    }
  }
  std::cout << "[ figures  ] carriers and passengers right in " << right_plain << " of " << kTrials
            << " without racing (" << runs_plain / kTrials << " runs per path), " << right_raced
            << " with racing (" << runs_raced / kTrials << " runs per path)\n";
  EXPECT_GE(right_plain, 38u);  // >= 95 %
  EXPECT_GE(right_raced, 38u);  // racing must not cost the answer
  EXPECT_LT(runs_raced, runs_plain);
}

TEST(Ablation, AStageNeedsTheRunsOfEveryCandidateAndTheSourceFirst) {
  const Config target = {{"p1", 1.0}, {"p3", 3.0}};
  std::map<std::string, RaceRuns> runs;
  auto path = decide_ablation({}, target, kSequences, kSeeds, 0.05, runs);
  ASSERT_EQ(path.to_run.size(), 1u);
  EXPECT_TRUE(path.to_run[0].config.empty());  // the source (the default), all seeds
  EXPECT_EQ(path.to_run[0].repeats, kSeeds);
  runs[config_key({})] = model_runs({}, 3);
  path = decide_ablation({}, target, kSequences, kSeeds, 0.05, runs);
  ASSERT_EQ(path.to_run.size(), 2u);  // both single changes, racing: 2 seeds first
  EXPECT_EQ(path.to_run[0].repeats, 2u);
  EXPECT_FALSE(path.finished);
}

}  // namespace
}  // namespace slamtune::analysis
