#pragma once
// Builds an optimiser from a study file's `optimizer:` node, e.g.
//   optimizer: {kind: ga, population: 200, generations: 15}
//   optimizer: {kind: bohb, max_resource: 27, eta: 3, resource: frames}
// Kinds: grid, random, ga, hyperband, tpe, bohb, nsga2, motpe; the keys of each and their
// defaults are in docs/usage/optim.md. An unknown kind or key, or a bad value, is an InputError
// naming source:line. `seed` (the study's) can be overridden by a `seed:` key. `objectives`
// is the study's count: above 1, a kind of one objective (ga, hyperband, tpe, bohb) is refused
// naming the kinds to use instead, and confirm_runs is refused.

#include <memory>
#include <string>

#include "optim/optimizer.hpp"

namespace YAML {
class Node;
}

namespace slamtune::optim {

std::unique_ptr<Optimizer> make_optimizer(const YAML::Node& node, const std::string& source,
                                          SearchSpace space, std::uint64_t seed,
                                          std::size_t objectives = 1);

// The kinds make_optimizer knows, in the order the documentation lists them.
const std::vector<std::string>& optimizer_kinds();

}  // namespace slamtune::optim
