#include "optim/multi_objective_benchmarks.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "optim/optimizer.hpp"
#include "optim/pareto.hpp"

namespace slamtune::optim {
namespace {

SearchSpace unit_cube(std::size_t variables) {
  if (variables < 2)
    throw std::invalid_argument("a two-objective test problem needs >= 2 variables");
  std::vector<Parameter> parameters;
  for (std::size_t i = 1; i <= variables; ++i) {
    parameters.push_back(Parameter::range(fmt::format("x{:02}", i), ParamType::kFloat, 0.0, 1.0));
  }
  return SearchSpace(std::move(parameters));
}

// The variables in order (names are zero-padded, so the config's order is theirs).
std::vector<double> variables_of(const Config& config) {
  std::vector<double> x;
  for (const auto& [name, value] : config) x.push_back(std::get<double>(value));
  return x;
}

double zdt_g(const std::vector<double>& x) {
  double sum = 0.0;
  for (std::size_t i = 1; i < x.size(); ++i) sum += x[i];
  return 1.0 + 9.0 * sum / static_cast<double>(x.size() - 1);
}

}  // namespace

MultiObjectiveFunction zdt1(std::size_t variables) {
  return {fmt::format("ZDT1 ({} variables)", variables),
          unit_cube(variables),
          {1.0, 1.0},
          2.0 / 3.0,
          [](const Config& c) {
            const auto x = variables_of(c);
            const double g = zdt_g(x);
            return std::vector<double>{x[0], g * (1.0 - std::sqrt(x[0] / g))};
          }};
}

MultiObjectiveFunction zdt2(std::size_t variables) {
  return {fmt::format("ZDT2 ({} variables)", variables),
          unit_cube(variables),
          {1.0, 1.0},
          1.0 / 3.0,
          [](const Config& c) {
            const auto x = variables_of(c);
            const double g = zdt_g(x);
            return std::vector<double>{x[0], g * (1.0 - (x[0] / g) * (x[0] / g))};
          }};
}

MultiObjectiveFunction dtlz2(std::size_t variables) {
  return {fmt::format("DTLZ2 ({} variables, 2 objectives)", variables),
          unit_cube(variables),
          {1.0, 1.0},
          1.0 - std::numbers::pi / 4.0,
          [](const Config& c) {
            const auto x = variables_of(c);
            double g = 0.0;
            for (std::size_t i = 1; i < x.size(); ++i) g += (x[i] - 0.5) * (x[i] - 0.5);
            const double angle = x[0] * std::numbers::pi / 2.0;
            return std::vector<double>{(1.0 + g) * std::cos(angle), (1.0 + g) * std::sin(angle)};
          }};
}

std::vector<std::vector<double>> run_multi_objective_benchmark(Optimizer& optimizer,
                                                               const MultiObjectiveFunction& f,
                                                               std::size_t evaluations,
                                                               std::size_t batch) {
  std::vector<std::vector<double>> told;
  while (told.size() < evaluations && !optimizer.finished()) {
    const auto requests = optimizer.ask(std::min(batch, evaluations - told.size()));
    if (requests.empty()) break;
    for (const auto& r : requests) {
      auto values = f.evaluate(r.config);
      optimizer.tell(r.id, Outcome::of_objectives(values));
      told.push_back(std::move(values));
    }
  }
  return told;
}

double hypervolume_after(const std::vector<std::vector<double>>& told, std::size_t count,
                         const MultiObjectiveFunction& f) {
  const std::size_t n = std::min(count, told.size());
  return hypervolume(std::span(told.data(), n), f.reference);
}

}  // namespace slamtune::optim
