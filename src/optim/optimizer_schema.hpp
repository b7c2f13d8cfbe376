#pragma once
// The schema of a train step's `optimizer:` (optim/optimizer.schema.json): its kind and each
// kind's settings, with their types, ranges and defaults. make_optimizer (optim/factory.hpp)
// builds from what it allows.

#include <nlohmann/json.hpp>

namespace slamtune::optim {

const nlohmann::json& optimizer_schema();

}  // namespace slamtune::optim
