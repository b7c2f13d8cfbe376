#include "core/schema_parts.hpp"

#include <stdexcept>

namespace slamtune {

namespace embedded {
extern const std::string_view space_entry_schema_json;
}  // namespace embedded

nlohmann::json parse_embedded_schema(std::string_view text, const std::string& name) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::logic_error("the built-in schema " + name + " is not JSON: " + e.what());
  }
}

nlohmann::json with_definition(nlohmann::json schema, const std::string& name,
                               const nlohmann::json& part) {
  nlohmann::json body = part;
  auto& definitions = schema["definitions"];
  if (body.contains("definitions")) {
    for (const auto& [key, value] : body["definitions"].items()) {
      if (definitions.contains(key) && definitions[key] != value)
        throw std::logic_error("schema definition '" + key + "' is defined twice, differently");
      definitions[key] = value;
    }
    body.erase("definitions");
  }
  for (const char* key : {"$schema", "$id", "title"}) body.erase(key);
  if (definitions.contains(name) && definitions[name] != body)
    throw std::logic_error("schema definition '" + name + "' is defined twice, differently");
  definitions[name] = std::move(body);
  return schema;
}

const nlohmann::json& space_entry_schema() {
  static const nlohmann::json schema =
      parse_embedded_schema(embedded::space_entry_schema_json, "space_entry.schema.json");
  return schema;
}

}  // namespace slamtune
