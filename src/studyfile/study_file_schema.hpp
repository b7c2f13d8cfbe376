#pragma once
// The study file's JSON Schema: studyfile/study_file.schema.json with the parts it holds taken
// in as definitions (a target, a search-space entry, an optimiser), as `slamtune schema study`
// prints it and docs/schema/study.schema.json publishes it for editors.

#include <nlohmann/json.hpp>

#include "core/yaml_schema.hpp"

namespace slamtune::studyfile {

const nlohmann::json& study_file_schema_json();
const YamlSchema& study_file_schema();  // compiled once

}  // namespace slamtune::studyfile
