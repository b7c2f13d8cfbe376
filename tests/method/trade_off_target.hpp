#pragma once
// A model target with a real trade-off between accuracy and speed, for multi-objective pipeline
// tests: ATE grows as parameter `a` leaves 0.7 (by `slope` (a - 0.7)^2), CPU time falls as `a`
// grows (2 / a seconds per 100 frames). The noise is a factor of the seed alone, so configs run
// on the same seeds share it (common random numbers), and each seed's trajectory digest differs.
#include <string>

#include "exec/run_executor.hpp"
#include "method/repeat_copies.hpp"
#include "storage/storage.hpp"

namespace slamtune::method::testing {

class TradeOffTarget : public exec::RunExecutor {
 public:
  // `default_a`: the target's own default, what a run of the default config (no `a`) uses.
  explicit TradeOffTarget(storage::Storage& storage, double slope = 1.0, double default_a = 1.0)
      : storage_(storage), slope_(slope), default_a_(default_a) {}
  bool execute(storage::StudyId study, const std::string& step) override {
    const auto worker = storage_.register_worker(study);
    while (const auto run = storage_.claim_run(study, worker.id, step)) {
      const auto trial = storage_.trial(run->trial);
      const auto it = trial.config.find("a");
      const double a = it == trial.config.end() ? default_a_ : to_double(it->second);
      storage::RunResultRecord result;
      result.outcome = target::Outcome::ok;
      const double noise = 1.0 + 0.01 * static_cast<double>(run->spec.seed % 7);
      result.metrics = {{"ate_rmse", (0.5 + slope_ * (a - 0.7) * (a - 0.7)) * noise},
                        {kTrajectoryDigestMetric, std::to_string(run->spec.seed)}};
      result.cpu_seconds =
          2.0 / a * static_cast<double>(run->spec.end_frame - run->spec.first_frame) / 100.0;
      result.wall_seconds = result.cpu_seconds;
      storage_.finish_run(run->id, worker.id, result);
      ++runs;
    }
    storage_.unregister_worker(worker.id);
    return true;
  }
  std::size_t runs = 0;

 private:
  storage::Storage& storage_;
  double slope_;
  double default_a_;
};

}  // namespace slamtune::method::testing
