// Anytime curves of every optimiser on noisy Branin and Hartmann-6: regret against the number
// of runs spent, averaged over seeds.
//
//   optim_anytime [seeds=20] [max_runs=400]   (--help)
//
// A run is one evaluation of the whole "sequence"; Hyperband and BOHB use the frames resource
// (R = 27, eta = 3): a trial over a fraction q of the frames costs q runs and is noisier by
// 1/sqrt(q). Two regrets (true value minus the minimum) are printed per checkpoint:
//   incumbent - of the config the optimiser would hand out now (best(): lowest observed value
//               at the highest resource), i.e. including the luck of picking under noise;
//   found     - of the best config evaluated on the whole sequence so far (what a re-test of
//               the optimiser's top configs can recover).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bench_cli.hpp"
#include "core/statistics.hpp"
#include "optim/benchmark_functions.hpp"
#include "optim/bohb.hpp"
#include "optim/genetic_algorithm.hpp"
#include "optim/grid_search.hpp"
#include "optim/hyperband.hpp"
#include "optim/random_search.hpp"
#include "optim/tpe.hpp"

using namespace slamtune;
using namespace slamtune::optim;

namespace {

struct Contender {
  std::string name;
  std::function<std::unique_ptr<Optimizer>(const SearchSpace&, std::uint64_t)> make;
};

std::vector<Contender> contenders() {
  HyperbandOptions h;
  h.max_resource = 27;
  h.resource = ResourceKind::kFrames;
  h.iterations = 0;
  return {
      {"grid", [](const SearchSpace& s, std::uint64_t) { return std::make_unique<GridSearch>(s); }},
      {"random", [](const SearchSpace& s,
                    std::uint64_t seed) { return std::make_unique<RandomSearch>(s, seed); }},
      {"ga(40x25)",
       [](const SearchSpace& s, std::uint64_t seed) {
         GeneticOptions o;
         o.population = 40;
         o.generations = 25;
         return std::make_unique<GeneticAlgorithm>(s, o, seed);
       }},
      {"hyperband", [h](const SearchSpace& s,
                        std::uint64_t seed) { return std::make_unique<Hyperband>(s, h, seed); }},
      {"tpe", [](const SearchSpace& s,
                 std::uint64_t seed) { return std::make_unique<Tpe>(s, TpeOptions{}, seed); }},
      {"bohb",
       [h](const SearchSpace& s, std::uint64_t seed) {
         BohbOptions o;
         o.hyperband = h;
         return std::make_unique<Bohb>(s, o, seed);
       }},
      // The resource of a short noisy SLAM sequence (bench/optim_stvo_anytime.sh): up to 3 runs
      // averaged, every rung over the whole sequence.
      {"bohb(repeats,R=3)",
       [](const SearchSpace& s, std::uint64_t seed) {
         BohbOptions o;
         o.hyperband.max_resource = 3;
         o.hyperband.resource = ResourceKind::kRepeats;
         o.hyperband.iterations = 0;
         return std::make_unique<Bohb>(s, o, seed);
       }},
  };
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Anytime curves of every optimiser on noisy Branin and Hartmann-6: mean regret against "
      "the number of runs spent (checkpoints 25, 50, 100, ... up to max_runs).",
      "optim_anytime"};
  int seeds = 20;
  double max_runs = 400;
  app.add_option("seeds", seeds, "seeds each curve is averaged over")
      ->capture_default_str()
      ->check(bench::at_least(1));
  app.add_option("max_runs", max_runs, "runs each optimiser may spend (the first checkpoint is 25)")
      ->capture_default_str()
      ->check(bench::at_least(25.0));
  CLI11_PARSE(app, argc, argv);
  std::vector<double> checkpoints;
  for (double r = 25; r <= max_runs; r *= 2) checkpoints.push_back(r);
  struct Problem {
    BenchmarkFunction f;
    double noise;
  };
  const std::vector<Problem> problems = {{branin(), 1.0}, {hartmann6(), 0.3}};
  for (const auto& [f, noise] : problems) {
    for (const char* metric : {"incumbent", "found"}) {
      std::printf("\n%s, noise sd %.2g, %d seeds: mean regret (%s) after N runs\n\n",
                  f.name.c_str(), noise, seeds, metric);
      std::printf("| optimiser |");
      for (const double c : checkpoints) std::printf(" %g |", c);
      std::printf("\n|---|");
      for (std::size_t i = 0; i < checkpoints.size(); ++i) std::printf("---:|");
      std::printf("\n");
      for (const auto& contender : contenders()) {
        std::vector<std::vector<double>> regrets(checkpoints.size());
        for (int s = 0; s < seeds; ++s) {
          auto o = contender.make(f.space, 500 + static_cast<std::uint64_t>(s));
          const auto curve =
              run_benchmark(*o, f, noise, max_runs, 900 + static_cast<std::uint64_t>(s));
          for (std::size_t i = 0; i < checkpoints.size(); ++i) {
            const double v = std::string(metric) == "incumbent"
                                 ? incumbent_at(curve, checkpoints[i])
                                 : best_full_at(curve, checkpoints[i]);
            if (std::isfinite(v)) regrets[i].push_back(v - f.minimum);
          }
        }
        std::printf("| %s |", contender.name.c_str());
        for (const auto& r : regrets) {
          if (r.empty()) {
            std::printf(" - |");
          } else {
            std::printf(" %.3f |", mean(r));
          }
        }
        std::printf("\n");
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
