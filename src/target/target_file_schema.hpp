#pragma once
// The target file's JSON Schema (target/target_file.schema.json), as `slamtune schema target`
// prints it and as the study file's inline `target:` uses it.

#include <nlohmann/json.hpp>

#include "core/yaml_schema.hpp"

namespace slamtune::target {

const nlohmann::json& target_file_schema_json();
const YamlSchema& target_file_schema();  // compiled once

}  // namespace slamtune::target
