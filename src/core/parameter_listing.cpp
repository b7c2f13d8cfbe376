#include "core/parameter_listing.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/input_error.hpp"

namespace slamtune {
namespace {

[[noreturn]] void fail(const std::string& source, const std::string& message) {
  throw InputError(source, 0, "parameter listing: " + message);
}

std::optional<double> optional_number(const nlohmann::json& entry, const char* key,
                                      const std::string& source, const std::string& name) {
  if (!entry.contains(key) || entry[key].is_null()) return std::nullopt;
  if (!entry[key].is_number()) fail(source, fmt::format("{}: {} must be a number", name, key));
  return entry[key].get<double>();
}

}  // namespace

const ParameterInfo* ParameterListing::find(std::string_view name) const {
  for (const auto& p : parameters) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

ParameterListing parse_parameter_listing(const nlohmann::json& json, const std::string& source) {
  if (!json.is_object() || !json.contains("parameters") || !json["parameters"].is_array()) {
    fail(source, "expected an object with an array \"parameters\"");
  }
  ParameterListing listing;
  for (const auto& entry : json["parameters"]) {
    if (!entry.is_object() || !entry.contains("name") || !entry["name"].is_string()) {
      // dump() with `replace`: a string that is not UTF-8 must not turn the message into a throw.
      fail(source, "every entry needs a string \"name\", got " +
                       entry.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    }
    ParameterInfo info;
    info.name = entry["name"].get<std::string>();
    if (listing.find(info.name)) fail(source, info.name + " is listed twice");
    if (!entry.contains("type") || !entry["type"].is_string()) {
      fail(source, info.name + ": needs a string \"type\"");
    }
    const auto type = param_type_from_string(entry["type"].get<std::string>());
    if (!type) {
      fail(source, fmt::format("{}: unknown type '{}' (int, float, bool or categorical)", info.name,
                               entry["type"].get<std::string>()));
    }
    info.type = *type;
    if (!entry.contains("default")) fail(source, info.name + ": needs a \"default\"");
    const auto& d = entry["default"];
    switch (info.type) {
      case ParamType::kInt:
        if (!d.is_number_integer()) fail(source, info.name + ": default must be an integer");
        info.default_value = d.get<std::int64_t>();
        break;
      case ParamType::kFloat:
        if (!d.is_number()) fail(source, info.name + ": default must be a number");
        info.default_value = d.get<double>();
        break;
      case ParamType::kBool:
        if (!d.is_boolean()) fail(source, info.name + ": default must be true or false");
        info.default_value = d.get<bool>();
        break;
      case ParamType::kCategorical:
        if (!d.is_string()) fail(source, info.name + ": default must be a string");
        info.default_value = d.get<std::string>();
        break;
    }
    info.min = optional_number(entry, "min", source, info.name);
    info.max = optional_number(entry, "max", source, info.name);
    if (info.min && info.max && *info.min > *info.max) {
      fail(source, fmt::format("{}: min {} is above max {}", info.name, *info.min, *info.max));
    }
    if (entry.contains("choices") && !entry["choices"].is_null()) {
      if (!entry["choices"].is_array()) fail(source, info.name + ": choices must be an array");
      for (const auto& c : entry["choices"]) {
        if (!c.is_string()) fail(source, info.name + ": choices must be strings");
        info.choices.push_back(c.get<std::string>());
      }
    }
    if (info.type == ParamType::kCategorical && info.choices.empty()) {
      fail(source, info.name + ": a categorical parameter needs \"choices\"");
    }
    if (entry.contains("description") && entry["description"].is_string()) {
      info.description = entry["description"].get<std::string>();
    }
    listing.parameters.push_back(std::move(info));
  }
  return listing;
}

nlohmann::json to_json(const ParameterListing& listing) {
  nlohmann::json parameters = nlohmann::json::array();
  for (const auto& p : listing.parameters) {
    nlohmann::json e = {{"name", p.name},
                        {"type", std::string(to_string(p.type))},
                        {"default", to_json(p.default_value)}};
    if (p.min) e["min"] = *p.min;
    if (p.max) e["max"] = *p.max;
    if (!p.choices.empty()) e["choices"] = p.choices;
    if (!p.description.empty()) e["description"] = p.description;
    parameters.push_back(std::move(e));
  }
  return {{"parameters", parameters}};
}

SearchSpace search_space_from_listing(const ParameterListing& listing,
                                      const std::vector<std::string>& names,
                                      const std::string& source) {
  SearchSpace space;
  for (const auto& name : names) {
    const auto* info = listing.find(name);
    if (!info) throw InputError(source, 0, "the target has no parameter " + name);
    if (space.find(name)) throw InputError(source, 0, "parameter " + name + " is named twice");
    try {
      switch (info->type) {
        case ParamType::kBool:
          space.add(Parameter::boolean(name, std::get<bool>(info->default_value)));
          break;
        case ParamType::kCategorical:
          space.add(Parameter::categorical(name, info->choices,
                                           std::get<std::string>(info->default_value)));
          break;
        case ParamType::kInt:
        case ParamType::kFloat: {
          auto values = thesis_values(info->type, to_double(info->default_value));
          std::erase_if(values, [&](const ParamValue& v) {
            const double x = to_double(v);
            return (info->min && x < *info->min) || (info->max && x > *info->max);
          });
          if (values.empty()) throw std::invalid_argument("no thesis value is within the bounds");
          space.add(Parameter::values(name, info->type, std::move(values), info->default_value));
          break;
        }
      }
    } catch (const std::invalid_argument& e) {
      throw InputError(source, 0, "parameter " + name + ": " + e.what());
    }
  }
  return space;
}

}  // namespace slamtune
