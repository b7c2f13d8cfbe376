#include "target/target_file_schema.hpp"

#include <string_view>

#include "core/schema_parts.hpp"

namespace slamtune {
namespace embedded {
extern const std::string_view target_file_schema_json;
}  // namespace embedded

namespace target {

const nlohmann::json& target_file_schema_json() {
  static const nlohmann::json schema =
      parse_embedded_schema(embedded::target_file_schema_json, "target_file.schema.json");
  return schema;
}

const YamlSchema& target_file_schema() {
  static const YamlSchema schema(target_file_schema_json());
  return schema;
}

}  // namespace target
}  // namespace slamtune
