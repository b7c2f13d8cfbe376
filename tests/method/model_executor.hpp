#pragma once
// A model of a SLAM system for pipeline tests: ATE is a smooth function of the config plus
// seeded noise, so steps, resume and statistics can be tested in milliseconds without any
// process. Parameter "a" matters (optimum 0.7), "b" barely, "placebo" not at all; a config
// with a >= 1.9 "crashes"; "c" has no effect on ATE but crashes the model at c >= 1.8.
#include <cmath>
#include <map>
#include <random>
#include <string>

#include "core/random.hpp"
#include "method/pipeline.hpp"

namespace slamtune::method::testing {

class ModelExecutor : public exec::RunExecutor {
 public:
  explicit ModelExecutor(storage::Storage& storage) : storage_(storage) {}

  bool execute(storage::StudyId study, const std::string& step) override {
    const auto worker = storage_.register_worker(study);
    while (const auto run = storage_.claim_run(study, worker.id, step)) {
      const auto trial = storage_.trial(run->trial);
      storage_.finish_run(run->id, worker.id, model(trial.config, run->spec));
      ++executed;
    }
    storage_.unregister_worker(worker.id);
    return true;
  }

  static double number(const Config& config, const std::string& name, double fallback) {
    const auto it = config.find(name);
    return it == config.end() ? fallback : to_double(it->second);
  }

  storage::RunResultRecord model(const Config& config, const storage::RunSpec& spec) const {
    storage::RunResultRecord result;
    result.wall_seconds = 0.5;
    const double a = number(config, "a", 1.0);
    const double b = number(config, "b", 1.0);
    if (a >= 1.9 || number(config, "c", 1.0) >= 1.8) {
      result.outcome = target::Outcome::crashed;
      result.cause = "killed by SIGSEGV";
      return result;
    }
    Rng rng(spec.seed);
    std::normal_distribution<double> noise(0.0, noise_std);
    const double scale = spec.sequence == "big" ? 10.0 : 1.0;
    const double frames = static_cast<double>(spec.end_frame - spec.first_frame) / 100.0;
    const double ate =
        scale * frames * (0.1 + 0.2 * (a - 0.7) * (a - 0.7) + 0.001 * b) + scale * noise(rng);
    result.outcome = target::Outcome::ok;
    result.metrics = {{"ate_rmse", std::max(ate, 1e-4)}};
    return result;
  }

  double noise_std = 0.002;
  std::size_t executed = 0;

 private:
  storage::Storage& storage_;
};

}  // namespace slamtune::method::testing
