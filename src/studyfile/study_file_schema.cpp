#include "studyfile/study_file_schema.hpp"

#include <string_view>

#include "core/schema_parts.hpp"
#include "optim/optimizer_schema.hpp"
#include "target/target_file_schema.hpp"

namespace slamtune {
namespace embedded {
extern const std::string_view study_file_schema_json;
}  // namespace embedded

namespace studyfile {

const nlohmann::json& study_file_schema_json() {
  static const nlohmann::json schema = [] {
    auto whole = parse_embedded_schema(embedded::study_file_schema_json, "study_file.schema.json");
    whole = with_definition(std::move(whole), "target", target::target_file_schema_json());
    whole = with_definition(std::move(whole), "space_entry", space_entry_schema());
    return with_definition(std::move(whole), "optimizer", optim::optimizer_schema());
  }();
  return schema;
}

const YamlSchema& study_file_schema() {
  static const YamlSchema schema(study_file_schema_json());
  return schema;
}

}  // namespace studyfile
}  // namespace slamtune
