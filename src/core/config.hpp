#pragma once
// A configuration of a SLAM system: named parameter values. Shared by the search space (which
// produces configs), targets (which write them into settings files) and storage (which keeps
// them). Kept to plain values so every layer can use it without knowing any other.

#include <cstdint>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <variant>

namespace slamtune {

using ParamValue = std::variant<bool, std::int64_t, double, std::string>;
// Ordered by name, so a config prints, hashes and stores the same way every time.
using Config = std::map<std::string, ParamValue>;

// Shortest text that reads back to the same value: "true", "42", "0.1" (round-trip exact
// for doubles, always with a '.' or exponent so it reads back as a float), or the string itself.
std::string to_string(const ParamValue& value);
// Value as a double for models and statistics (bool -> 0/1); throws for strings.
double to_double(const ParamValue& value);

nlohmann::json to_json(const ParamValue& value);
nlohmann::json to_json(const Config& config);
ParamValue param_value_from_json(const nlohmann::json& j);
Config config_from_json(const nlohmann::json& j);

// Stable one-line text of a config ("a=1,b=0.5"), usable as a key for de-duplication.
std::string config_key(const Config& config);

}  // namespace slamtune
