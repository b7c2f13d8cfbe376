#pragma once
// stvo's parameter table: every field of Settings under a dotted name (ORB-SLAM2's names where the
// meaning matches), with type, default, valid range and a one-line description. It prints the
// machine-readable list a tuner builds its search space from, and applies overrides from a flat
// YAML file or `key=value` text, rejecting unknown keys and out-of-range values by name.

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "vo/settings.hpp"

namespace slamtune::vo {

enum class ParamType { integer, real, boolean, categorical };
std::string_view to_string(ParamType type);

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::real;
  double min = 0.0;  // integer / real only
  double max = 0.0;
  std::vector<std::string> choices;  // categorical only
  std::string description;
  std::variant<int Settings::*, double Settings::*, bool Settings::*, std::string Settings::*>
      field;
};

// The table, in a stable order (grouped by stage).
const std::vector<ParamSpec>& parameter_specs();
const ParamSpec* find_parameter(std::string_view name);

// Current value of a parameter as text ("20", "1.2", "true", "huber").
std::string value_text(const Settings& settings, const ParamSpec& spec);

// `{"parameters":[{"name","type","default","min","max","choices"?,"description"}, ...]}` with
// the defaults of `Settings{}`.
nlohmann::json parameters_json();
// A human-readable table of the same.
std::string parameters_text();

// Sets one parameter from text. Unknown name, unparsable or out-of-range value -> InputError
// naming `source`/`line`, the key and its valid range.
void set_parameter(Settings& settings, std::string_view name, std::string_view value,
                   const std::string& source = "--set", std::size_t line = 0);
// "key=value".
void apply_assignment(Settings& settings, std::string_view assignment);
// A flat YAML mapping `key: value`; errors name the file and line.
void apply_yaml_file(Settings& settings, const std::filesystem::path& file);

// Checks relations between parameters (e.g. minThFAST <= iniThFAST, TH_LOW <= TH_HIGH).
void validate_settings(const Settings& settings);

}  // namespace slamtune::vo
