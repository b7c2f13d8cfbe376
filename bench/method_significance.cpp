// How often does the sensitivity analysis call a placebo significant? Draws sweeps with no
// influence at all (ATE = noise) and counts p < alpha: the false-positive rate should be about
// alpha for both p-value methods (exact permutation n <= 10, t-approximation above), and the
// bootstrap CI should cover 0 about as often. Also the cost of one exact p-value at n = 10.
// Takes no arguments (--help describes it).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "core/random.hpp"
#include "core/significance.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "False-positive rate of the Spearman p-value (exact permutation for n <= 10, "
      "t-approximation above) and of the bootstrap CI on sweeps with no influence (both should "
      "be about alpha = 0.05), and the cost of one exact p-value at n = 10. No arguments.",
      "method_significance"};
  CLI11_PARSE(app, argc, argv);
  using namespace slamtune;
  const double alpha = 0.05;
  for (const std::size_t n : {7u, 10u, 21u, 41u}) {
    const int trials = n <= 10 ? 300 : 3000;
    Rng rng(42 + n);
    std::normal_distribution<double> noise(0.2, 0.02);
    int rejected = 0, ci_excludes_zero = 0;
    for (int t = 0; t < trials; ++t) {
      std::vector<double> x, y;
      for (std::size_t i = 0; i < n; ++i) {
        x.push_back(static_cast<double>(i));
        y.push_back(noise(rng));
      }
      const auto test = spearman_test(x, y);
      if (test.p_value < alpha) ++rejected;
      const auto ci = bootstrap_spearman_interval(x, y, 400, 0.95, derive_seed(7, t));
      if (ci.lower > 0.0 || ci.upper < 0.0) ++ci_excludes_zero;
    }
    std::printf(
        "n=%2zu  %-5s  false positives %.3f (alpha %.2f)  bootstrap CI excludes 0: %.3f  (%d "
        "sweeps)\n",
        n, n <= kExactSpearmanMaxN ? "exact" : "t", static_cast<double>(rejected) / trials, alpha,
        static_cast<double>(ci_excludes_zero) / trials, trials);
  }
  std::vector<double> x, y;
  for (int i = 0; i < 10; ++i) {
    x.push_back(i);
    y.push_back((i * 7) % 10);
  }
  const auto start = std::chrono::steady_clock::now();
  const auto test = spearman_test(x, y);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::printf("exact p-value at n=10 (10! = 3628800 orderings): %.1f ms (rho %.4f, p %.4f)\n", ms,
              test.rho, test.p_value);
  return 0;
}
