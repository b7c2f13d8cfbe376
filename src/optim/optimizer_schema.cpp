#include "optim/optimizer_schema.hpp"

#include <string_view>

#include "core/schema_parts.hpp"

namespace slamtune {
namespace embedded {
extern const std::string_view optimizer_schema_json;
}  // namespace embedded

namespace optim {

const nlohmann::json& optimizer_schema() {
  static const nlohmann::json schema =
      parse_embedded_schema(embedded::optimizer_schema_json, "optimizer.schema.json");
  return schema;
}

}  // namespace optim
}  // namespace slamtune
