// Coverage of the 95 % interval rules on log-normal ATEs (issue 19): positive, right-skewed
// errors with a run-to-run spread of 30-50 %, as a threaded SLAM system gives. For each rule,
// sigma and n: the share of draws whose interval covers the rule's parameter (t, z and the BCa
// bootstrap: the mean exp(mu + sigma^2 / 2); log-t: the geometric mean exp(mu), and, for
// comparison, the mean), and how often the lower bound is below zero.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "bench_cli.hpp"
#include "core/random.hpp"
#include "core/skewed_intervals.hpp"
#include "core/statistics.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "Coverage of nominal 95 % intervals (t, z, log-t, BCa bootstrap) on log-normal ATEs, "
      "sigma 0.3 and 0.5, n = 3, 5, 10, 30.",
      "interval_coverage"};
  std::size_t draws = 10000;
  std::size_t resamples = 2000;
  app.add_option("draws", draws, "samples of n ATEs per cell")
      ->check(slamtune::bench::at_least<std::size_t>(100));
  app.add_option("resamples", resamples, "bootstrap resamples per interval")
      ->check(slamtune::bench::at_least<std::size_t>(100));
  CLI11_PARSE(app, argc, argv);
  using namespace slamtune;
  std::printf("%zu draws per cell, BCa with %zu resamples; ATE = exp(N(log 0.1, sigma))\n\n", draws,
              resamples);
  std::printf(
      "| sigma | n | t: mean | t: lower < 0 | z: mean | log-t: geometric mean | log-t: mean | "
      "bootstrap: mean |\n|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const double sigma : {0.3, 0.5}) {
    const double median = 0.1;
    const double mean_value = median * std::exp(0.5 * sigma * sigma);
    for (const std::size_t n : {3u, 5u, 10u, 30u}) {
      Rng rng(derive_seed(static_cast<std::uint64_t>(sigma * 100), n));
      std::normal_distribution<double> normal(std::log(median), sigma);
      std::size_t t_cover = 0, t_negative = 0, z_cover = 0, log_median = 0, log_mean = 0,
                  boot_cover = 0;
      std::vector<double> v(n);
      const auto covers = [](double lo, double hi, double x) { return lo <= x && x <= hi; };
      for (std::size_t d = 0; d < draws; ++d) {
        for (double& x : v) x = std::exp(normal(rng));
        const auto t = mean_confidence_interval(v, 0.95, IntervalKind::student_t);
        const auto z = mean_confidence_interval(v, 0.95, IntervalKind::normal_z);
        const auto lt = log_t_interval(v);
        const auto bca = bca_bootstrap_mean_interval(v, 0.95, resamples, derive_seed(7, d));
        t_cover += covers(t.lower, t.upper, mean_value);
        t_negative += t.lower < 0.0;
        z_cover += covers(z.lower, z.upper, mean_value);
        log_median += covers(lt.lower, lt.upper, median);
        log_mean += covers(lt.lower, lt.upper, mean_value);
        boot_cover += covers(bca.lower, bca.upper, mean_value);
      }
      const auto pct = [&](std::size_t k) {
        return 100.0 * static_cast<double>(k) / static_cast<double>(draws);
      };
      std::printf("| %.1f | %zu | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f |\n", sigma, n,
                  pct(t_cover), pct(t_negative), pct(z_cover), pct(log_median), pct(log_mean),
                  pct(boot_cover));
      std::fflush(stdout);
    }
  }
  return 0;
}
