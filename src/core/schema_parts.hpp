#pragma once
// JSON Schemas made of parts: each layer writes the schema of what it reads (a space entry in
// core, an optimiser in optim, a target in target), and a file that holds such a part (a study
// file holds all three) takes it in as one of its definitions. Parts are compiled into the
// programs from the folders' *.schema.json (cmake/warnings.cmake).

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace slamtune {

// Parses an embedded schema text; throws std::logic_error naming `name` when it is not JSON.
nlohmann::json parse_embedded_schema(std::string_view text, const std::string& name);

// `schema` with `part` as definitions[name]: the part's own definitions join the schema's (a
// name defined twice differently is a std::logic_error), and its $schema, $id and title are
// dropped, so "#/definitions/..." references keep working in the whole.
nlohmann::json with_definition(nlohmann::json schema, const std::string& name,
                               const nlohmann::json& part);

// The schema of one search-space entry (core/space_entry.schema.json).
const nlohmann::json& space_entry_schema();

}  // namespace slamtune
