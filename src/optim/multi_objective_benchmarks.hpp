#pragma once
// Standard two-objective test problems with known Pareto fronts, for the multi-objective
// optimisers' tests and bench/optim_pareto.cpp (Zitzler, Deb, Thiele, "Comparison of
// multiobjective evolutionary algorithms: empirical results", Evolutionary Computation 2000;
// Deb, Thiele, Laumanns, Zitzler, "Scalable test problems for evolutionary multiobjective
// optimization", 2005). Variables x01, x02, ... each a float in [0, 1]; both objectives
// minimised. Against the reference point (1, 1):
//   ZDT1: f1 = x1, f2 = g (1 - sqrt(f1 / g)), g = 1 + 9 mean(x2..xn); front f2 = 1 - sqrt(f1)
//         (g = 1), hypervolume 2/3.
//   ZDT2: f2 = g (1 - (f1 / g)^2); front f2 = 1 - f1^2 (concave), hypervolume 1/3.
//   DTLZ2 (2 objectives): f1 = (1 + g) cos(x1 pi/2), f2 = (1 + g) sin(x1 pi/2),
//         g = sum over x2..xn of (x - 1/2)^2; front the quarter circle f1^2 + f2^2 = 1,
//         hypervolume 1 - pi/4.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/search_space.hpp"

namespace slamtune::optim {

class Optimizer;

struct MultiObjectiveFunction {
  std::string name;
  SearchSpace space;
  std::vector<double> reference;   // the hypervolume reference point
  double front_hypervolume = 0.0;  // of the true Pareto front against `reference`
  std::function<std::vector<double>(const Config&)> evaluate;
};

MultiObjectiveFunction zdt1(std::size_t variables = 30);
MultiObjectiveFunction zdt2(std::size_t variables = 30);
MultiObjectiveFunction dtlz2(std::size_t variables = 11);

// Asks one at a time (or `batch` at a time), tells each request the function's values, until
// `evaluations` are told or the optimiser finishes; returns the values in the order told.
// The optimiser must have been set to the function's objective count.
std::vector<std::vector<double>> run_multi_objective_benchmark(Optimizer& optimizer,
                                                               const MultiObjectiveFunction& f,
                                                               std::size_t evaluations,
                                                               std::size_t batch = 1);

// Hypervolume of the first `count` values (all when count exceeds them) against f's reference.
double hypervolume_after(const std::vector<std::vector<double>>& told, std::size_t count,
                         const MultiObjectiveFunction& f);

}  // namespace slamtune::optim
