// Ask + tell latency of every optimiser with 1,000 and 10,000 trials in its history.
// Goals: TPE ask <= 1 ms at 10,000 trials (issue 5; Optuna's TPE takes ~85 ms at 1,000);
// MO-TPE ask <= 5 ms at 1,000 trials (issue 34).
//
//   optim_latency [measured_asks=200] [kinds=grid,random,ga,hyperband,tpe,bohb,nsga2,motpe]
//
// nsga2 and motpe get two objectives: the smooth function below (accuracy) and a cost that
// falls as the first parameter grows (speed), so the front is a real trade-off.
//
// The space is the thesis's: five parameters, 21 values each by the thesis rule, plus a
// continuous log-scaled float so that nothing is accidentally finite. Outcomes are a smooth
// function plus noise, with 10 % failures, so every optimiser exercises its ranking.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "bench_cli.hpp"
#include "core/random_draw.hpp"
#include "core/search_space.hpp"
#include "optim/bohb.hpp"
#include "optim/genetic_algorithm.hpp"
#include "optim/grid_search.hpp"
#include "optim/hyperband.hpp"
#include "optim/motpe.hpp"
#include "optim/nsga2.hpp"
#include "optim/random_search.hpp"
#include "optim/tpe.hpp"

using namespace slamtune;
using namespace slamtune::optim;
using Clock = std::chrono::steady_clock;

namespace {

// CPU time of this thread: the machine is shared, so wall time would count other programs.
double thread_cpu_us() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e6 + static_cast<double>(t.tv_nsec) * 1e-3;
}

SearchSpace thesis_space() {
  return SearchSpace(
      {Parameter::thesis("ORBextractor.iniThFAST", ParamType::kInt, ParamValue{std::int64_t{12}}),
       Parameter::thesis("ORBextractor.nLevels", ParamType::kInt, ParamValue{std::int64_t{8}}),
       Parameter::thesis("GlobalBundleAdjustment.Iterations", ParamType::kInt,
                         ParamValue{std::int64_t{20}}),
       Parameter::thesis("ReconstructH.minParallax", ParamType::kFloat, ParamValue{1.0}),
       Parameter::thesis("MapPoint.minObservations", ParamType::kInt, ParamValue{std::int64_t{3}}),
       Parameter::range("Tracking.chi2", ParamType::kFloat, 0.5, 50, true)});
}

Outcome evaluate(const SearchSpace& space, const Config& c, Rng& rng, std::size_t objectives) {
  if (draw_unit(rng) < 0.1) return Outcome::failure("lost");
  double sum = 0.0;
  for (const auto& p : space.parameters()) {
    const double u = p.to_unit(c.at(p.name())) - 0.4;
    sum += u * u;
  }
  const double accuracy = sum + 0.05 * draw_normal(rng);
  if (objectives == 1) return Outcome::success(accuracy);
  const double cost =
      1.0 - space.parameters().front().to_unit(c.at(space.parameters().front().name()));
  return Outcome::of_objectives({accuracy, cost + 0.05 * draw_normal(rng)});
}

std::unique_ptr<Optimizer> make(const std::string& kind, const SearchSpace& space) {
  if (kind == "grid") return std::make_unique<GridSearch>(space);
  if (kind == "random") return std::make_unique<RandomSearch>(space, 1);
  if (kind == "ga") {
    GeneticOptions o;
    o.generations = 1000;  // never finishes within the bench
    return std::make_unique<GeneticAlgorithm>(space, o, 1);
  }
  HyperbandOptions h;
  h.max_resource = 27;
  h.iterations = 0;
  if (kind == "hyperband") return std::make_unique<Hyperband>(space, h, 1);
  if (kind == "tpe") return std::make_unique<Tpe>(space, TpeOptions{}, 1);
  if (kind == "nsga2") {
    Nsga2Options o;
    o.generations = 1000;  // never finishes within the bench
    auto nsga2 = std::make_unique<Nsga2>(space, o, 1);
    nsga2->set_objectives(2);
    return nsga2;
  }
  if (kind == "motpe") {
    auto motpe = std::make_unique<MoTpe>(space, motpe_default_options(), 1);
    motpe->set_objectives(2);
    return motpe;
  }
  BohbOptions b;
  b.hyperband = h;
  return std::make_unique<Bohb>(space, b, 1);
}

struct Timing {
  double ask_mean_us = 0.0;
  double ask_median_us = 0.0;
  double ask_p95_us = 0.0;
  double tell_mean_us = 0.0;
};

// Sequential ask(1)/tell until `history` trials are told, then times `measured` more.
Timing measure(Optimizer& o, std::size_t history, std::size_t measured, Rng& rng) {
  while (o.trials().size() < history) {
    const auto r = o.ask(1);
    if (r.empty()) break;
    o.tell(r[0].id, evaluate(o.space(), r[0].config, rng, o.objectives()));
  }
  std::vector<double> asks;
  double tells = 0.0;
  for (std::size_t k = 0; k < measured; ++k) {
    const double t0 = thread_cpu_us();
    const auto r = o.ask(1);
    const double t1 = thread_cpu_us();
    if (r.empty()) break;
    const auto outcome = evaluate(o.space(), r[0].config, rng, o.objectives());
    const double t2 = thread_cpu_us();
    o.tell(r[0].id, outcome);
    const double t3 = thread_cpu_us();
    asks.push_back(t1 - t0);
    tells += t3 - t2;
  }
  Timing t;
  if (asks.empty()) return t;
  for (const double a : asks) t.ask_mean_us += a / static_cast<double>(asks.size());
  std::sort(asks.begin(), asks.end());
  t.ask_median_us = asks[asks.size() / 2];
  t.ask_p95_us = asks[asks.size() * 95 / 100];
  t.tell_mean_us = tells / static_cast<double>(asks.size());
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Ask + tell latency of every optimiser with 1,000 and 10,000 trials in its history, in "
      "thread CPU time per call (goals: TPE ask <= 1 ms at 10,000 trials, MO-TPE ask <= 5 ms "
      "at 1,000).",
      "optim_latency"};
  std::size_t measured = 200;
  const std::vector<std::string> all_kinds = {"grid", "random", "ga",    "hyperband",
                                              "tpe",  "bohb",   "nsga2", "motpe"};
  std::vector<std::string> kinds = all_kinds;
  app.add_option("measured_asks", measured,
                 "asks (and tells) timed per optimiser, after its history is filled")
      ->capture_default_str()
      ->check(bench::at_least(std::size_t{1}));
  app.add_option("kinds", kinds,
                 "comma-separated optimisers to time (BOHB at 10,000 trials alone takes minutes "
                 "to fill)")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::IsMember(all_kinds));
  CLI11_PARSE(app, argc, argv);
  const auto space = thesis_space();
  std::printf("ask+tell latency, sequential, %zu asks measured after the history is filled\n",
              measured);
  std::printf(
      "space: 5 thesis-rule parameters (21 values) + 1 log-scaled float; 10 %% failures\n\n");
  std::printf("thread CPU time per call, microseconds\n\n");
  std::printf(
      "| optimiser | history | ask mean | ask median | ask p95 | tell mean | whole run (s) |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|\n");
  for (const std::string& kind : kinds) {
    for (const std::size_t history : {std::size_t{1000}, std::size_t{10000}}) {
      Rng rng(7);
      auto o = make(kind, space);
      const auto t0 = Clock::now();
      const auto t = measure(*o, history, measured, rng);
      const double fill_s = std::chrono::duration<double>(Clock::now() - t0).count();
      std::printf("| %s | %zu | %.1f | %.1f | %.1f | %.1f | %.1f |\n", kind.c_str(), history,
                  t.ask_mean_us, t.ask_median_us, t.ask_p95_us, t.tell_mean_us, fill_s);
      std::fflush(stdout);
    }
  }
  return 0;
}
