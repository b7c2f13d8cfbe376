#pragma once
// What a target says about its parameters: the JSON printed by `stvo --print-params --json`
// (and by any other target adapter):
//   {"parameters": [{"name": "...", "type": "int|float|bool|categorical", "default": ...,
//                    "min": ..., "max": ..., "choices": [...], "description": "..."}]}
// min/max/choices/description are optional. A search space is built from a subset of it.

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/search_space.hpp"

namespace slamtune {

struct ParameterInfo {
  std::string name;
  ParamType type = ParamType::kFloat;
  ParamValue default_value;
  std::optional<double> min;  // the values the target accepts (not the search range)
  std::optional<double> max;
  std::vector<std::string> choices;  // categorical only
  std::string description;
};

struct ParameterListing {
  std::vector<ParameterInfo> parameters;
  const ParameterInfo* find(std::string_view name) const;
};

// Parses the listing; throws InputError(source, 0, ...) naming the entry and field at fault.
ParameterListing parse_parameter_listing(const nlohmann::json& json, const std::string& source);
nlohmann::json to_json(const ParameterListing& listing);

// A space over the named parameters of `listing`: numeric ones by the thesis rule around their
// default (clipped to the target's min/max), bools {false, true}, categoricals their choices.
// Throws InputError(source, 0, ...) for an unknown name or a numeric default of 0 (the rule
// gives an empty range there: define that parameter in the study file instead).
SearchSpace search_space_from_listing(const ParameterListing& listing,
                                      const std::vector<std::string>& names,
                                      const std::string& source);

}  // namespace slamtune
