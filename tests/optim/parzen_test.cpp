// The Parzen estimators behind TPE: normalised densities, the binned form agreeing with the
// exact one, sampling that follows the density.
#include "optim/parzen.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/random_draw.hpp"
#include "optim/tpe.hpp"

namespace slamtune::optim {
namespace {

double integrate(const TruncatedGaussianMixture& m) {
  double sum = 0.0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) sum += m.pdf((i + 0.5) / n);
  return sum / n;
}

TEST(Parzen, ExactAndBinnedDensitiesIntegrateToOneAndAgree) {
  Rng rng(3);
  std::vector<double> points;
  for (int i = 0; i < 800; ++i) {
    points.push_back(std::clamp(0.3 + 0.1 * draw_normal(rng), 0.0, 1.0));
  }
  const auto exact = TruncatedGaussianMixture::adaptive(points, 1.0);
  std::vector<double> counts(256, 0.0);
  double s = 0.0;
  double ss = 0.0;
  for (const double p : points) {
    counts[std::min<std::size_t>(255, static_cast<std::size_t>(p * 256))] += 1.0;
    s += p;
    ss += p * p;
  }
  const double n = static_cast<double>(points.size());
  const auto binned =
      TruncatedGaussianMixture::binned(counts, std::sqrt(ss / n - s * s / n / n), 1.0);
  EXPECT_NEAR(integrate(exact), 1.0, 1e-3);
  EXPECT_NEAR(integrate(binned), 1.0, 1e-3);
  // Both estimate N(0.3, 0.1): density ~3.99 at the mode, ~0.54 two sd away.
  for (const double x : {0.1, 0.2, 0.3, 0.4, 0.5}) {
    const double truth =
        std::exp(-0.5 * std::pow((x - 0.3) / 0.1, 2)) / (0.1 * std::sqrt(2 * std::numbers::pi));
    EXPECT_NEAR(binned.pdf(x), truth, 0.1 * truth + 0.05) << x;
    EXPECT_NEAR(exact.pdf(x), truth, 0.15 * truth + 0.05) << x;
  }
  // Samples follow the density: their mean is the points' mean.
  double mean = 0.0;
  for (int i = 0; i < 4000; ++i) mean += binned.sample(rng) / 4000;
  EXPECT_NEAR(mean, 0.3, 0.02);
}

TEST(Parzen, CategoricalIsSmoothedCounts) {
  const std::vector<double> counts = {3, 0, 1};
  const SmoothedCategorical c(counts, 1.0);
  EXPECT_NEAR(c.pdf(0), (3 + 1.0 / 3) / 5, 1e-12);
  EXPECT_NEAR(c.pdf(1), (1.0 / 3) / 5, 1e-12);
  EXPECT_NEAR(c.pdf(0) + c.pdf(1) + c.pdf(2), 1.0, 1e-12);
}

// Past exact_limit the bad group is binned; the search must work as well there.
TEST(Tpe, KeepsImprovingWhenTheHistoryIsBinned) {
  const SearchSpace space({Parameter::range("x", ParamType::kFloat, 0, 1),
                           Parameter::range("y", ParamType::kFloat, 0, 1)});
  TpeOptions o;
  o.exact_limit = 32;
  Tpe tpe(space, o, 1);
  const auto f = [](const Config& c) {
    return std::pow(std::get<double>(c.at("x")) - 0.71, 2) +
           std::pow(std::get<double>(c.at("y")) - 0.23, 2);
  };
  double best_100 = 1e9;
  for (int i = 0; i < 300; ++i) {
    for (const auto& r : tpe.ask(1)) tpe.tell(r.id, Outcome::success(f(r.config)));
    if (i == 99) best_100 = tpe.best()->outcome->value();
  }
  EXPECT_LT(best_100, 1e-3);
  EXPECT_LT(tpe.best()->outcome->value(), best_100);
  // Late proposals concentrate near the optimum.
  std::size_t near = 0;
  for (std::size_t i = 250; i < 300; ++i) near += f(tpe.trials()[i].request.config) < 0.01;
  EXPECT_GT(near, 25u);
}

}  // namespace
}  // namespace slamtune::optim
