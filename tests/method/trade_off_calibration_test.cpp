// Calibration of "as accurate, but faster" over whole pipelines (issue 34): on a model target
// with a real config x sequence structure, a config truly 20 % worse in accuracy is called "not
// worse within 10 %" (recommended) in <= 5 % of 100 pipelines, and one truly equal in >= 80 %.
// Each pipeline has its own seed: its own training, front, race and test (12 seeds per test
// sequence). The power depends on the structure: a test sequence is a claim about that
// sequence, so a config x sequence effect is not averaged away by seeds. With the effect's
// spread at 2 % and 5 % seed noise the equal config is recommended in 84 of 100; at 3 % in 56
// (and with 8 test seeds in 68 and 51): the figures in docs/usage/method.md.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "core/random.hpp"
#include "method/recommendation.hpp"
#include "trade_off_study.hpp"

namespace slamtune::method {
namespace {

// ATE = base x truth(a) x exp(u + e): u ~ N(0, effect_sd) for each config and sequence (the
// config x sequence effect, fixed once drawn: a config helps on one street and hurts on
// another), e ~ N(0, 0.05) for each run (its own seed noise). truth(a) is 1 for the default
// (a = 1) and `factor` for every other config; CPU time falls as 2 / a, so every config above
// a = 1 is truly faster.
class CalibrationTarget : public exec::RunExecutor {
 public:
  CalibrationTarget(storage::Storage& storage, double factor, double effect_sd, std::uint64_t world)
      : storage_(storage), factor_(factor), effect_sd_(effect_sd), world_(world) {}
  bool execute(storage::StudyId study, const std::string& step) override {
    const auto worker = storage_.register_worker(study);
    while (const auto run = storage_.claim_run(study, worker.id, step)) {
      const auto trial = storage_.trial(run->trial);
      const auto it = trial.config.find("a");
      const double a = it == trial.config.end() ? 1.0 : to_double(it->second);
      const auto config = std::hash<std::string>{}(config_key(trial.config));
      const auto sequence = std::hash<std::string>{}(run->spec.sequence);
      Rng effect(derive_seed(derive_seed(world_, config), sequence));
      Rng noise(derive_seed(derive_seed(run->spec.seed, config), sequence));
      std::normal_distribution<double> u(0.0, effect_sd_), e(0.0, 0.05);
      const double truth = it == trial.config.end() ? 1.0 : factor_;
      storage::RunResultRecord result;
      result.outcome = target::Outcome::ok;
      result.metrics = {{"ate_rmse", 0.5 * truth * std::exp(u(effect) + e(noise))},
                        {kTrajectoryDigestMetric, std::to_string(run->spec.seed)}};
      result.cpu_seconds =
          2.0 / a * static_cast<double>(run->spec.end_frame - run->spec.first_frame) / 100.0;
      result.wall_seconds = result.cpu_seconds;
      storage_.finish_run(run->id, worker.id, result);
    }
    storage_.unregister_worker(worker.id);
    return true;
  }

 private:
  storage::Storage& storage_;
  double factor_;
  double effect_sd_;
  std::uint64_t world_;
};

struct Counts {
  std::size_t survived = 0;     // pipelines where the race let a candidate through
  std::size_t recommended = 0;  // pipelines that recommend a config
};

Counts pipelines(double factor, double effect_sd, std::size_t seeds, std::size_t count) {
  Counts counts;
  for (std::size_t k = 1; k <= count; ++k) {
    // A config below a = 1 is slower, so it cannot survive; above, it is truly faster, and the
    // accuracy claim is what decides.
    auto text = testing::study_text(", margin: 10%, prefer: speed", "1.0", k);
    const std::string repeats = "repeats: " + std::to_string(seeds) + "}";
    for (std::size_t at = 0; (at = text.find("repeats: 8}", at)) != std::string::npos;
         at += repeats.size())
      text.replace(at, 11, repeats);
    const auto study = testing::run_study_on(text, [&](storage::Storage& storage) {
      return std::make_unique<CalibrationTarget>(storage, factor, effect_sd, 1000 + k);
    });
    const auto& race = *study.results.validations.at(0).trade_off;
    bool any = false;
    for (const auto& c : race.candidates) any = any || c.state == RaceState::survived;
    counts.survived += any;
    counts.recommended += recommend(study.file, study.results).use_config;
  }
  return counts;
}

TEST(TradeOffCalibration, AConfigTruly20PercentWorseIsCalledNotWorseInAtMost5Percent) {
  constexpr std::size_t kPipelines = 100;
  const auto counts = pipelines(1.2, 0.03, 12, kPipelines);
  std::cout << "[ figures  ] 20 % worse: a race survivor in " << counts.survived << " of "
            << kPipelines << " pipelines, recommended in " << counts.recommended << "\n";
  EXPECT_LE(counts.recommended, 5u);
  EXPECT_LE(counts.survived, 5u);
}

TEST(TradeOffCalibration, AConfigTrulyEqualIsCalledNotWorseInAtLeast80Percent) {
  constexpr std::size_t kPipelines = 100;
  const auto counts = pipelines(1.0, 0.02, 12, kPipelines);
  std::cout << "[ figures  ] truly equal: a race survivor in " << counts.survived << " of "
            << kPipelines << " pipelines, recommended in " << counts.recommended << "\n";
  EXPECT_GE(counts.recommended, 80u);
}

}  // namespace
}  // namespace slamtune::method
