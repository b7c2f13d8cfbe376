// A search space as JSON and back: what a study stores so that its readers (the importance
// analysis, exports) know the exact space a step tuned without asking the target again.
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/search_space.hpp"

namespace slamtune {

namespace {

nlohmann::json parameter_json(const Parameter& p) {
  nlohmann::json j = {{"name", p.name()},
                      {"type", std::string(to_string(p.type()))},
                      {"log", p.log()},
                      {"grid_points", p.grid_points()}};
  if (p.is_numeric()) {
    j["min"] = p.min();
    j["max"] = p.max();
  }
  if (p.is_discrete()) {
    nlohmann::json values = nlohmann::json::array();
    for (const auto& v : p.values()) values.push_back(to_json(v));
    j["values"] = std::move(values);
  }
  if (p.default_value()) j["default"] = to_json(*p.default_value());
  return j;
}

Parameter parameter_from_json(const nlohmann::json& j) {
  if (!j.is_object())
    throw std::invalid_argument("a parameter must be a JSON object: " +
                                j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  const auto name = j.at("name").get<std::string>();
  const auto type = param_type_from_string(j.at("type").get<std::string>());
  if (!type)
    throw std::invalid_argument("parameter " + name + ": unknown type " +
                                j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  const bool log = j.value("log", false);
  std::optional<ParamValue> default_value;
  if (const auto d = j.find("default"); d != j.end()) default_value = param_value_from_json(*d);
  if (const auto list = j.find("values"); list != j.end()) {
    std::vector<ParamValue> values;
    for (const auto& v : *list) {
      auto value = param_value_from_json(v);
      // JSON writes the float 2.0 as 2, which reads back as an int.
      if (*type == ParamType::kFloat && std::holds_alternative<std::int64_t>(value))
        value = ParamValue{to_double(value)};
      values.push_back(std::move(value));
    }
    return Parameter::values(name, *type, std::move(values), std::move(default_value), log);
  }
  return Parameter::range(name, *type, j.at("min").get<double>(), j.at("max").get<double>(), log,
                          std::move(default_value), j.value("grid_points", kThesisPoints));
}

}  // namespace

nlohmann::json to_json(const SearchSpace& space) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& p : space.parameters()) j.push_back(parameter_json(p));
  return j;
}

SearchSpace search_space_from_json(const nlohmann::json& j) {
  if (!j.is_array())
    throw std::invalid_argument("a search space must be a JSON array: " +
                                j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  SearchSpace space;
  try {
    for (const auto& p : j) space.add(parameter_from_json(p));
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("not a stored search space: ") + e.what());
  }
  return space;
}

}  // namespace slamtune
