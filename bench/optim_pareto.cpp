// The multi-objective optimisers on test problems with known fronts (issue 34's goals):
//   - NSGA-II on ZDT1 (30 variables): median hypervolume over the seeds within 20,000
//     evaluations (population 100 x 200 generations), goal >= 0.655 of the front's 0.6667;
//   - MO-TPE on ZDT1 and DTLZ2 (5 variables): median hypervolume after 200 evaluations, goal at
//     least random search's after 1,000.
// Hypervolume against the reference point (1, 1), of every point told so far.
//
//   optim_pareto [seeds=10] [--part nsga2|motpe|all]   (--help)
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "bench_cli.hpp"
#include "optim/motpe.hpp"
#include "optim/multi_objective_benchmarks.hpp"
#include "optim/nsga2.hpp"
#include "optim/random_search.hpp"

using namespace slamtune;
using namespace slamtune::optim;
using Clock = std::chrono::steady_clock;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string list(const std::vector<double>& v) {
  return fmt::format("{:.4f}", fmt::join(v, " "));
}

// Hypervolume after each checkpoint, one row per seed.
std::vector<std::vector<double>> hypervolumes(
    const MultiObjectiveFunction& f,
    const std::function<std::unique_ptr<Optimizer>(std::uint64_t)>& make, std::size_t seeds,
    std::size_t evaluations, const std::vector<std::size_t>& checkpoints) {
  std::vector<std::vector<double>> rows;
  for (std::size_t s = 0; s < seeds; ++s) {
    auto optimizer = make(1 + s);
    optimizer->set_objectives(2);
    const auto told = run_multi_objective_benchmark(*optimizer, f, evaluations);
    std::vector<double> row;
    for (const std::size_t c : checkpoints) row.push_back(hypervolume_after(told, c, f));
    rows.push_back(row);
  }
  return rows;
}

std::vector<double> column(const std::vector<std::vector<double>>& rows, std::size_t k) {
  std::vector<double> c;
  for (const auto& r : rows) c.push_back(r[k]);
  return c;
}

void nsga2_part(std::size_t seeds) {
  const auto f = zdt1(30);
  std::printf("## NSGA-II on %s, population 100, 200 generations\n\n", f.name.c_str());
  std::printf("front hypervolume %.4f (reference (1, 1)); goal: median >= 0.655 at 20,000\n\n",
              f.front_hypervolume);
  const std::vector<std::size_t> checkpoints = {2000, 5000, 10000, 20000};
  const auto t0 = Clock::now();
  const auto rows = hypervolumes(
      f,
      [&](std::uint64_t seed) {
        Nsga2Options o;
        o.population = 100;
        o.generations = 200;
        return std::make_unique<Nsga2>(f.space, o, seed);
      },
      seeds, 20000, checkpoints);
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("| evaluations | median HV | min | max | per seed |\n|---:|---:|---:|---:|---|\n");
  for (std::size_t k = 0; k < checkpoints.size(); ++k) {
    const auto c = column(rows, k);
    std::printf("| %zu | %.4f | %.4f | %.4f | %s |\n", checkpoints[k], median(c),
                *std::min_element(c.begin(), c.end()), *std::max_element(c.begin(), c.end()),
                list(c).c_str());
  }
  std::printf("\n%zu seeds in %.1f s\n\n", seeds, seconds);
}

void motpe_part(std::size_t seeds) {
  for (const auto& f : {zdt1(5), dtlz2(5)}) {
    std::printf("## MO-TPE against random search on %s\n\n", f.name.c_str());
    std::printf(
        "front hypervolume %.4f (reference (1, 1)); goal: MO-TPE at 200 >= random at "
        "1,000\n\n",
        f.front_hypervolume);
    const std::vector<std::size_t> checkpoints = {100, 200, 500, 1000};
    const auto t0 = Clock::now();
    const auto motpe =
        hypervolumes(f,
                     [&](std::uint64_t seed) {
                       return std::make_unique<MoTpe>(f.space, motpe_default_options(), seed);
                     },
                     seeds, 200, {100, 200});
    const double motpe_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    const auto random = hypervolumes(
        f, [&](std::uint64_t seed) { return std::make_unique<RandomSearch>(f.space, seed); }, seeds,
        1000, checkpoints);
    std::printf("| optimiser | evaluations | median HV | min | max |\n|---|---:|---:|---:|---:|\n");
    for (std::size_t k = 0; k < 2; ++k) {
      const auto c = column(motpe, k);
      std::printf("| motpe | %zu | %.4f | %.4f | %.4f |\n",
                  k == 0 ? std::size_t{100} : std::size_t{200}, median(c),
                  *std::min_element(c.begin(), c.end()), *std::max_element(c.begin(), c.end()));
    }
    for (std::size_t k = 0; k < checkpoints.size(); ++k) {
      const auto c = column(random, k);
      std::printf("| random | %zu | %.4f | %.4f | %.4f |\n", checkpoints[k], median(c),
                  *std::min_element(c.begin(), c.end()), *std::max_element(c.begin(), c.end()));
    }
    const double m200 = median(column(motpe, 1));
    const double r1000 = median(column(random, 3));
    std::printf(
        "\nMO-TPE at 200: %.4f, random at 1,000: %.4f -> %s (MO-TPE %zu seeds in %.1f "
        "s)\n\n",
        m200, r1000, m200 >= r1000 ? "goal met" : "goal NOT met", seeds, motpe_seconds);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "NSGA-II and MO-TPE on ZDT1 and DTLZ2: median hypervolume over seeds against the "
      "goals of issue 34.",
      "optim_pareto"};
  std::size_t seeds = 10;
  std::string part = "all";
  app.add_option("seeds", seeds, "seeds per optimiser")
      ->capture_default_str()
      ->check(bench::at_least(std::size_t{1}));
  app.add_option("--part", part, "which goals to measure")
      ->capture_default_str()
      ->check(CLI::IsMember({"nsga2", "motpe", "all"}));
  CLI11_PARSE(app, argc, argv);
  if (part != "motpe") nsga2_part(seeds);
  if (part != "nsga2") motpe_part(seeds);
  return 0;
}
