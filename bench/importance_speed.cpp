// Importance with interactions on a big train step: 10,000 trials x 10 parameters.
// Goal (issue 16): <= 2 s on one core, forest training included: both forests (log ATE over the
// successful trials, the failure indicator over all of them) fitted and decomposed into every
// main effect and every pair, which is what `slamtune importance` and the report do.
//
//   importance_speed [--trials 10000] [--parameters 10] [--repeats 3] [--seed 1]   (--help)
//
// The trials are a model of a tuned SLAM system: log ATE = 0.8 x_0 + 0.4 x_1 + 1.2 (x_2 - 0.25)
// (x_3 - 0.25) + noise (sd 0.05) in unit coordinates, every other parameter inert; a trial
// fails when x_4 > 0.9 and, at random, 2 % of the others. Fractions of the variance of log ATE
// (x uniform): p0 0.57, p1 0.14, p2 0.08, p3 0.08, p2 x p3 0.11, noise 0.03. Parameters are
// thesis-rule lists, float ranges (some log-scaled) and a categorical, as the recorded space of
// a train step.
// Times are the process's CPU time (the machine is shared: wall time would count other
// programs; CPU time counts every thread of this one) and wall time; run it under
// `taskset -c 0` for one core.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "bench_cli.hpp"
#include "core/random_draw.hpp"
#include "core/search_space.hpp"
#include "method/step_importance.hpp"

using namespace slamtune;

namespace {

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

SearchSpace bench_space(std::size_t parameters) {
  SearchSpace space;
  for (std::size_t i = 0; i < parameters; ++i) {
    const std::string name = "p" + std::to_string(i);
    if (i % 4 == 1) {
      space.add(Parameter::range(name, ParamType::kFloat, 0.01, 10.0, true));
    } else if (i % 4 == 3 && i > 3) {
      space.add(Parameter::categorical(name, {"fast", "balanced", "accurate", "off"}));
    } else if (i % 2 == 0) {
      space.add(Parameter::thesis(name, ParamType::kInt, ParamValue{std::int64_t{20}}));
    } else {
      space.add(Parameter::range(name, ParamType::kFloat, 0.0, 1.0));
    }
  }
  return space;
}

double unit_of(const Parameter& p, const ParamValue& value) {
  if (p.is_numeric()) return p.to_unit(value);
  return (static_cast<double>(*p.index_of(value)) + 0.5) / static_cast<double>(p.values().size());
}

method::TrainResult bench_trials(const SearchSpace& space, std::size_t trials, Rng& rng) {
  method::TrainResult train;
  train.name = "bench";
  train.optimizer = "random";
  train.space = space;
  const auto& ps = space.parameters();
  for (std::size_t t = 0; t < trials; ++t) {
    method::TrainTrialView trial;
    trial.optimizer_id = static_cast<std::int64_t>(t);
    trial.finished = true;
    trial.config = space.sample(rng);
    std::vector<double> x;
    for (const auto& p : ps) x.push_back(unit_of(p, trial.config.at(p.name())));
    const auto at = [&](std::size_t i) { return i < x.size() ? x[i] : 0.5; };
    const bool fails = at(4) > 0.9 || draw_unit(rng) < 0.02;
    if (!fails) {
      trial.objective = std::exp(0.8 * at(0) + 0.4 * at(1) + 1.2 * (at(2) - 0.25) * (at(3) - 0.25) +
                                 0.05 * draw_normal(rng));
    }
    train.trials.push_back(std::move(trial));
  }
  return train;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Importance with interactions (fANOVA on two random forests, training included) of a train "
      "step of --trials trials x --parameters parameters; goal (issue 16): <= 2 s on one core at "
      "10,000 x 10. Prints CPU and wall time per run and the largest effects.",
      "importance_speed"};
  std::size_t trials = 10000, parameters = 10, repeats = 3;
  std::uint64_t seed = 1;
  app.add_option("--trials", trials, "trials of the train step")
      ->check(bench::at_least<std::size_t>(10))
      ->capture_default_str();
  app.add_option("--parameters", parameters, "tuned parameters")
      ->check(bench::at_least<std::size_t>(5))
      ->capture_default_str();
  app.add_option("--repeats", repeats, "timed runs")
      ->check(bench::at_least<std::size_t>(1))
      ->capture_default_str();
  app.add_option("--seed", seed, "seed of the trials")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  Rng rng(seed);
  const auto space = bench_space(parameters);
  const auto train = bench_trials(space, trials, rng);
  analysis::StepImportance importance;
  double best_cpu = 1e300, best_wall = 1e300;
  for (std::size_t r = 0; r < repeats; ++r) {
    const double cpu0 = process_cpu_seconds();
    const auto wall0 = std::chrono::steady_clock::now();
    importance = method::train_step_importance(train);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const double cpu = process_cpu_seconds() - cpu0;
    std::printf("run %zu: %.3f s CPU, %.3f s wall\n", r + 1, cpu, wall);
    best_cpu = std::min(best_cpu, cpu);
    best_wall = std::min(best_wall, wall);
  }
  std::printf(
      "importance of %zu trials x %zu parameters (%zu failed; two %zu-tree forests trained and "
      "decomposed, %zu main effects and %zu pairs each): best %.3f s CPU, %.3f s wall; goal "
      "<= 2 s on one core: %s\n",
      importance.trials, parameters, importance.failed, analysis::ForestOptions{}.trees,
      importance.ate.main_effects.size(), importance.ate.interactions.size(), best_cpu, best_wall,
      best_cpu <= 2.0 ? "met" : "NOT met");
  for (const auto& line : analysis::importance_lines(importance, 0.01)) {
    std::printf("%s\n", line.c_str());
  }
  return 0;
}
