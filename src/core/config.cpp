#include "core/config.hpp"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string_view>

namespace slamtune {

namespace {

// The text of `value` appended to `out`: to_string and config_key share it, and config_key (a
// million calls for a big train step's table) needs no string per value.
void append_value(std::string& out, const ParamValue& value) {
  if (const auto* b = std::get_if<bool>(&value)) {
    out += *b ? "true" : "false";
  } else if (const auto* i = std::get_if<std::int64_t>(&value)) {
    char buffer[24];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, *i);
    out.append(buffer, end);
  } else if (const auto* d = std::get_if<double>(&value)) {
    char buffer[64];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, *d);
    const std::string_view text(buffer, static_cast<std::size_t>(end - buffer));
    out += text;
    // Keep floats recognisable as floats when written into settings files ("2" -> "2.0").
    if (std::isfinite(*d) && text.find_first_of(".eE") == std::string_view::npos) out += ".0";
  } else {
    out += std::get<std::string>(value);
  }
}

}  // namespace

std::string to_string(const ParamValue& value) {
  std::string text;
  append_value(text, value);
  return text;
}

double to_double(const ParamValue& value) {
  if (const auto* b = std::get_if<bool>(&value)) return *b ? 1.0 : 0.0;
  if (const auto* i = std::get_if<std::int64_t>(&value)) return static_cast<double>(*i);
  if (const auto* d = std::get_if<double>(&value)) return *d;
  throw std::invalid_argument("parameter value '" + std::get<std::string>(value) +
                              "' is categorical, not a number");
}

nlohmann::json to_json(const ParamValue& value) {
  return std::visit([](const auto& v) { return nlohmann::json(v); }, value);
}

nlohmann::json to_json(const Config& config) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, value] : config) j[name] = to_json(value);
  return j;
}

ParamValue param_value_from_json(const nlohmann::json& j) {
  if (j.is_boolean()) return j.get<bool>();
  if (j.is_number_integer()) return j.get<std::int64_t>();
  if (j.is_number_float()) return j.get<double>();
  if (j.is_string()) return j.get<std::string>();
  throw std::invalid_argument("parameter value must be a bool, number or string, got " +
                              j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

Config config_from_json(const nlohmann::json& j) {
  if (!j.is_object())
    throw std::invalid_argument("a config must be a JSON object, got " +
                                j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  Config config;
  for (const auto& [name, value] : j.items()) config[name] = param_value_from_json(value);
  return config;
}

std::string config_key(const Config& config) {
  std::string key;
  for (const auto& [name, value] : config) {
    if (!key.empty()) key += ',';
    key += name;
    key += '=';
    append_value(key, value);
  }
  return key;
}

}  // namespace slamtune
