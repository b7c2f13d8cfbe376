#pragma once
// A YAML document as JSON, for checking it against a JSON Schema, with where each value and
// each key was written. Plain scalars take their YAML 1.2 core-schema type (null, true/false,
// whole numbers, finite numbers, otherwise text); quoted scalars stay text, as YAML says.

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

namespace slamtune {

struct SourcePosition {
  std::size_t line = 0;    // 1-based, 0 when unknown
  std::size_t column = 0;  // 1-based, 0 when unknown
};

struct LocatedYaml {
  nlohmann::json value;
  // By JSON pointer ("" the document, "/steps/0/train"): where the value starts, and where the
  // key that names it starts (members of mappings only).
  std::map<std::string, SourcePosition> values;
  std::map<std::string, SourcePosition> keys;

  SourcePosition value_at(const std::string& pointer) const;
  SourcePosition key_at(const std::string& pointer) const;  // the value's when no key
};

// Throws InputError naming `source` and the line of a key that is a list or mapping, or of a
// nesting deeper than 64 levels.
LocatedYaml locate_yaml(const YAML::Node& document, const std::string& source);

// A JSON pointer as a key path for messages: "/steps/2/train/budget" -> "steps[2].train.budget".
std::string key_path(const std::string& pointer);

}  // namespace slamtune
