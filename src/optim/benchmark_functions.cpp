#include "optim/benchmark_functions.hpp"

#include <fmt/format.h>
#include <cmath>
#include <limits>

#include <numbers>

#include "core/random_draw.hpp"
#include "optim/optimizer.hpp"

namespace slamtune::optim {
namespace {

double branin_config(const Config& c) {
  return branin_value(std::get<double>(c.at("x1")), std::get<double>(c.at("x2")));
}

double hartmann6_config(const Config& c) {
  double x[6];
  for (int i = 0; i < 6; ++i) x[i] = std::get<double>(c.at(fmt::format("x{}", i + 1)));
  return hartmann6_value(x);
}

}  // namespace

double branin_value(double x1, double x2) {
  constexpr double pi = std::numbers::pi;
  const double b = 5.1 / (4 * pi * pi);
  const double c = 5 / pi;
  const double t = 1 / (8 * pi);
  const double y = x2 - b * x1 * x1 + c * x1 - 6;
  return y * y + 10 * (1 - t) * std::cos(x1) + 10;
}

double hartmann6_value(const double (&x)[6]) {
  static constexpr double alpha[4] = {1.0, 1.2, 3.0, 3.2};
  static constexpr double a[4][6] = {{10, 3, 17, 3.5, 1.7, 8},
                                     {0.05, 10, 17, 0.1, 8, 14},
                                     {3, 3.5, 1.7, 10, 17, 8},
                                     {17, 8, 0.05, 10, 0.1, 14}};
  static constexpr double p[4][6] = {{0.1312, 0.1696, 0.5569, 0.0124, 0.8283, 0.5886},
                                     {0.2329, 0.4135, 0.8307, 0.3736, 0.1004, 0.9991},
                                     {0.2348, 0.1451, 0.3522, 0.2883, 0.3047, 0.6650},
                                     {0.4047, 0.8828, 0.8732, 0.5743, 0.1091, 0.0381}};
  double sum = 0.0;
  for (int i = 0; i < 4; ++i) {
    double inner = 0.0;
    for (int j = 0; j < 6; ++j) inner += a[i][j] * (x[j] - p[i][j]) * (x[j] - p[i][j]);
    sum += alpha[i] * std::exp(-inner);
  }
  return -sum;
}

BenchmarkFunction branin() {
  SearchSpace space({Parameter::range("x1", ParamType::kFloat, -5, 10),
                     Parameter::range("x2", ParamType::kFloat, 0, 15)});
  return {"branin", std::move(space), 0.397887, &branin_config};
}

BenchmarkFunction hartmann6() {
  std::vector<Parameter> params;
  for (int i = 1; i <= 6; ++i) {
    params.push_back(Parameter::range(fmt::format("x{}", i), ParamType::kFloat, 0, 1));
  }
  return {"hartmann6", SearchSpace(std::move(params)), -3.32237, &hartmann6_config};
}

double noisy_run(const BenchmarkFunction& f, const Config& config, double noise_sd, Rng& rng) {
  return f.evaluate(config) + noise_sd * draw_normal(rng);
}

std::vector<AnytimePoint> run_benchmark(Optimizer& optimizer, const BenchmarkFunction& f,
                                        double noise_sd, double max_runs, std::uint64_t noise_seed,
                                        std::size_t batch) {
  Rng noise(noise_seed);
  std::vector<AnytimePoint> curve;
  double runs = 0.0;
  double best_evaluated = std::numeric_limits<double>::infinity();
  double best_full = std::numeric_limits<double>::infinity();
  while (runs < max_runs && !optimizer.finished()) {
    const auto requests = optimizer.ask(batch);
    if (requests.empty()) break;
    for (const auto& r : requests) {
      // A prefix of the frames is a noisier estimate of the whole: the noise of a run over a
      // fraction q of the frames is noise_sd / sqrt(q); repeats average it down further.
      const double sd = noise_sd / std::sqrt(r.fidelity.frames_fraction);
      double sum = 0.0;
      for (int k = 0; k < r.fidelity.repeats; ++k) sum += noisy_run(f, r.config, sd, noise);
      optimizer.tell(r.id, Outcome::success(sum / r.fidelity.repeats));
      runs += r.fidelity.repeats * r.fidelity.frames_fraction;
      const double truth = f.evaluate(r.config);
      best_evaluated = std::min(best_evaluated, truth);
      if (r.fidelity.frames_fraction >= 1.0) best_full = std::min(best_full, truth);
      // Before any full-fidelity success (a bracket still on prefixes) the incumbent is the best
      // of the highest resource so far.
      if (const auto* incumbent = optimizer.incumbent()) {
        curve.push_back(
            {runs, f.evaluate(incumbent->config), incumbent->mean(), best_evaluated, best_full});
      } else {
        const auto* best = optimizer.best();
        curve.push_back({runs, f.evaluate(best->request.config), best->outcome->value(),
                         best_evaluated, best_full});
      }
    }
  }
  return curve;
}

double incumbent_at(const std::vector<AnytimePoint>& curve, double runs) {
  double value = std::numeric_limits<double>::quiet_NaN();
  for (const auto& p : curve) {
    if (p.runs > runs) break;
    value = p.incumbent_true;
  }
  return value;
}

double best_evaluated_at(const std::vector<AnytimePoint>& curve, double runs) {
  double value = std::numeric_limits<double>::quiet_NaN();
  for (const auto& p : curve) {
    if (p.runs > runs) break;
    value = p.best_evaluated_true;
  }
  return value;
}

double best_full_at(const std::vector<AnytimePoint>& curve, double runs) {
  double value = std::numeric_limits<double>::quiet_NaN();
  for (const auto& p : curve) {
    if (p.runs > runs) break;
    value = p.best_full_true;
  }
  return value;
}

}  // namespace slamtune::optim
