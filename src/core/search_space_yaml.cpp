// search_space_from_yaml: the `space:` mapping of a study file.
#include <yaml-cpp/yaml.h>

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "core/input_error.hpp"
#include "core/parameter_listing.hpp"
#include "core/parse_number.hpp"
#include "core/search_space.hpp"

namespace slamtune {
namespace {

constexpr std::array kEntryKeys = {"type",   "default", "min",    "max", "log",
                                   "values", "rule",    "points", "step"};

bool has_key(const YAML::Node& map, const char* key) {
  return static_cast<bool>(map[key]);
}

std::size_t line_of(const YAML::Node& node) {
  const auto mark = node.Mark();
  return mark.line >= 0 ? static_cast<std::size_t>(mark.line) + 1 : 0;
}

// One entry's context, so every error says file:line and which parameter.
struct EntryContext {
  const std::string& source;
  const std::string& name;

  [[noreturn]] void fail(const YAML::Node& at, const std::string& message) const {
    throw InputError(source, line_of(at), "space parameter " + name + ": " + message);
  }
};

// A plain scalar as the value it reads as: true/false, an integer, a float, else text. Quoted
// scalars ("12") stay text, so a categorical choice can look like a number.
ParamValue scalar_value(const YAML::Node& node) {
  const std::string& text = node.Scalar();
  if (node.Tag() == "!") return ParamValue{text};
  if (text == "true" || text == "True" || text == "TRUE") return ParamValue{true};
  if (text == "false" || text == "False" || text == "FALSE") return ParamValue{false};
  if (const auto i = parse_int64(text)) return ParamValue{*i};
  if (const auto d = parse_finite_double(text)) return ParamValue{*d};
  return ParamValue{text};
}

bool is_number(const ParamValue& v) {
  return std::holds_alternative<std::int64_t>(v) || std::holds_alternative<double>(v);
}

// `value` as a value of `type`, or nullopt if it cannot be one (3.0 is an int, 3 is a float).
std::optional<ParamValue> convert(const ParamValue& value, ParamType type) {
  switch (type) {
    case ParamType::kInt:
      if (std::holds_alternative<std::int64_t>(value)) return value;
      if (const auto* d = std::get_if<double>(&value); d && *d == std::floor(*d)) {
        return ParamValue{static_cast<std::int64_t>(*d)};
      }
      return std::nullopt;
    case ParamType::kFloat:
      if (is_number(value)) return ParamValue{to_double(value)};
      return std::nullopt;
    case ParamType::kBool:
      if (std::holds_alternative<bool>(value)) return value;
      return std::nullopt;
    case ParamType::kCategorical:
      return ParamValue{to_string(value)};
  }
  return std::nullopt;
}

double number_at(const EntryContext& ctx, const YAML::Node& node, const char* key) {
  if (!node.IsScalar()) ctx.fail(node, fmt::format("{} must be a number", key));
  const auto v = scalar_value(node);
  if (!is_number(v)) {
    ctx.fail(node, fmt::format("{} must be a number, got '{}'", key, node.Scalar()));
  }
  return to_double(v);
}

ParamValue typed_value(const EntryContext& ctx, const YAML::Node& node, ParamType type,
                       const char* what) {
  if (!node.IsScalar()) ctx.fail(node, fmt::format("{} must be a single value", what));
  const auto v = convert(scalar_value(node), type);
  if (!v) {
    ctx.fail(node, fmt::format("{} '{}' is not a {} value", what, node.Scalar(), to_string(type)));
  }
  return *v;
}

// The type a list of values reads as when no type is given.
ParamType infer_list_type(const std::vector<ParamValue>& values) {
  const auto all = [&](auto pred) { return std::all_of(values.begin(), values.end(), pred); };
  if (all([](const ParamValue& v) { return std::holds_alternative<bool>(v); })) {
    return ParamType::kBool;
  }
  if (all([](const ParamValue& v) { return std::holds_alternative<std::int64_t>(v); })) {
    return ParamType::kInt;
  }
  if (all([](const ParamValue& v) { return is_number(v); })) return ParamType::kFloat;
  return ParamType::kCategorical;
}

// The entry's mapping (an empty entry is the thesis rule on the target's default).
YAML::Node entry_mapping(const EntryContext& ctx, const YAML::Node& key_node,
                         const YAML::Node& node) {
  if (!node.IsNull() && !node.IsMap()) {
    ctx.fail(node.IsDefined() ? node : key_node,
             "expected a mapping such as {rule: thesis}, {values: [1, 2]} or "
             "{type: float, min: 0.1, max: 2}");
  }
  YAML::Node entry = node.IsMap() ? node : YAML::Node(YAML::NodeType::Map);
  for (const auto& kv : entry) {
    const auto key = kv.first.Scalar();
    if (std::find(kEntryKeys.begin(), kEntryKeys.end(), key) == kEntryKeys.end()) {
      ctx.fail(kv.first, fmt::format("unknown key '{}' (known: type, default, min, max, log, "
                                     "values, rule, points, step)",
                                     key));
    }
  }
  return entry;
}

// The values listed under values:, as written.
std::vector<ParamValue> listed_values(const EntryContext& ctx, const YAML::Node& entry) {
  std::vector<ParamValue> listed;
  if (const auto v = entry["values"]) {
    if (!v.IsSequence() || v.size() == 0) ctx.fail(v, "values must be a non-empty list");
    for (const auto& item : v) {
      if (!item.IsScalar()) ctx.fail(item, "each of values must be a single value");
      listed.push_back(scalar_value(item));
    }
  }
  return listed;
}

// Type: given, from the target, or inferred from the values or numbers written.
ParamType entry_type(const EntryContext& ctx, const YAML::Node& entry, const YAML::Node& where,
                     const ParameterInfo* info, const std::vector<ParamValue>& listed) {
  const auto at = [&](const char* key) { return entry[key]; };
  std::optional<ParamType> type;
  if (const auto t = at("type")) {
    type = param_type_from_string(t.Scalar());
    if (!type) {
      ctx.fail(t, fmt::format("unknown type '{}' (int, float, bool or categorical)", t.Scalar()));
    }
    if (info && info->type != *type) {
      ctx.fail(t, fmt::format("the target declares it {}, not {}", to_string(info->type),
                              to_string(*type)));
    }
  } else if (info) {
    type = info->type;
  }

  if (!type) {
    if (!listed.empty()) {
      type = infer_list_type(listed);
    } else {
      // From min/max/default as written: any of them a float makes the parameter float.
      bool any = false;
      bool any_float = false;
      for (const char* key : {"min", "max", "default"}) {
        if (const auto n = at(key); n && n.IsScalar()) {
          const auto v = scalar_value(n);
          if (std::holds_alternative<bool>(v) && std::string(key) == "default") {
            type = ParamType::kBool;
          } else if (is_number(v)) {
            any = true;
            any_float = any_float || std::holds_alternative<double>(v);
          }
        }
      }
      if (!type && any) type = any_float ? ParamType::kFloat : ParamType::kInt;
    }
  }
  if (!type && has_key(entry, "rule")) {
    ctx.fail(where, "the thesis rule [default/2, 2*default] needs a default (add default:)");
  }
  if (!type) ctx.fail(where, "cannot tell its type: add type: int|float|bool|categorical");

  return *type;
}

// Keys that apply to numbers only, or that do not combine with a list of values.
void check_entry_keys(const EntryContext& ctx, const YAML::Node& entry, ParamType type,
                      bool listed) {
  const auto at = [&](const char* key) { return entry[key]; };
  const bool numeric = type == ParamType::kInt || type == ParamType::kFloat;
  const auto has = [&](const char* key) { return static_cast<bool>(at(key)); };
  if (!numeric) {
    for (const char* key : {"min", "max", "log", "rule", "points", "step"}) {
      if (has(key)) ctx.fail(at(key), fmt::format("{} applies to int and float parameters", key));
    }
  }
  if (listed) {
    for (const char* key : {"min", "max", "rule", "points", "step"}) {
      if (has(key)) ctx.fail(at(key), fmt::format("{} cannot be combined with values", key));
    }
  }
}

// The range of a numeric entry without a list: the thesis rule's, or min and max (the target's
// when not given), checked against the target's bounds.
std::pair<double, double> numeric_range(const EntryContext& ctx, const YAML::Node& entry,
                                        const YAML::Node& where, bool thesis,
                                        const std::optional<ParamValue>& default_value,
                                        const ParameterInfo* info) {
  const auto at = [&](const char* key) { return entry[key]; };
  const auto has = [&](const char* key) { return static_cast<bool>(at(key)); };
  if (thesis && !default_value) {
    ctx.fail(where, "the thesis rule [default/2, 2*default] needs a default (add default:)");
  }
  std::optional<double> min;
  std::optional<double> max;
  if (thesis) {
    const double lambda = to_double(*default_value);
    if (lambda == 0.0) {
      ctx.fail(where, "the thesis rule is empty for a default of 0: give min and max");
    }
    min = std::min(lambda / 2.0, 2.0 * lambda);
    max = std::max(lambda / 2.0, 2.0 * lambda);
  }
  if (has("min")) min = number_at(ctx, at("min"), "min");
  if (has("max")) max = number_at(ctx, at("max"), "max");
  if (!min && info && info->min) min = info->min;
  if (!max && info && info->max) max = info->max;
  if (!min || !max) ctx.fail(where, "a range needs min and max");
  if (!(*min < *max)) {
    ctx.fail(has("min") ? at("min") : where,
             fmt::format("empty range: min {} must be below max {}", *min, *max));
  }
  if (info && info->min && *min < *info->min && has("min")) {
    ctx.fail(at("min"), fmt::format("min {} is below the target's minimum {}", *min, *info->min));
  }
  if (info && info->max && *max > *info->max && has("max")) {
    ctx.fail(at("max"), fmt::format("max {} is above the target's maximum {}", *max, *info->max));
  }
  return {*min, *max};
}

// A numeric entry without a list: the thesis rule, or a range (continuous unless points/step
// are given).
Parameter numeric_parameter(const EntryContext& ctx, const YAML::Node& entry,
                            const YAML::Node& where, ParamType type,
                            const std::optional<ParamValue>& default_value,
                            const ParameterInfo* info) {
  const auto at = [&](const char* key) { return entry[key]; };
  const auto has = [&](const char* key) { return static_cast<bool>(at(key)); };
  bool thesis = false;
  if (const auto r = at("rule")) {
    if (r.Scalar() != "thesis") {
      ctx.fail(r, fmt::format("unknown rule '{}' (the only rule is thesis)", r.Scalar()));
    }
    thesis = true;
  } else if (!has("min") && !has("max") && !has("points") && !has("step")) {
    thesis = true;  // the methodology's default space for a parameter with a default
  }
  const auto [min_value, max_value] = numeric_range(ctx, entry, where, thesis, default_value, info);
  const std::optional<double> min = min_value, max = max_value;
  bool log = false;
  if (const auto l = at("log")) {
    if (l.Scalar() != "true" && l.Scalar() != "false") ctx.fail(l, "log must be true or false");
    log = l.Scalar() == "true";
  }
  int points = kThesisPoints;
  if (const auto p = at("points")) {
    const auto v = scalar_value(p);
    if (!std::holds_alternative<std::int64_t>(v) || std::get<std::int64_t>(v) < 2 ||
        std::get<std::int64_t>(v) > 1000000) {
      ctx.fail(
          p, fmt::format("points must be a whole number from 2 to 1000000, got '{}'", p.Scalar()));
    }
    points = static_cast<int>(std::get<std::int64_t>(v));
  }
  if (default_value) {
    const double d = to_double(*default_value);
    if (d < *min || d > *max) {
      ctx.fail(
          has("default") ? at("default") : where,
          fmt::format("default {} is outside [{}, {}]", to_string(*default_value), *min, *max));
    }
  }

  std::vector<ParamValue> values;
  if (const auto s = at("step")) {
    if (has("points")) ctx.fail(s, "give points or step, not both");
    if (log) ctx.fail(s, "step does not combine with log: give points instead");
    const double step = number_at(ctx, s, "step");
    if (!(step > 0.0)) ctx.fail(s, "step must be positive");
    const double count = std::floor((*max - *min) / step * (1 + 1e-12)) + 1;
    if (count > 1e6) ctx.fail(s, "step gives more than 1,000,000 values");
    // Evenly spaced from min with the given step: max is hit when the step divides the range.
    const double last = *min + (count - 1) * step;
    values = count < 2 ? std::vector<ParamValue>{ParamValue{*min}}
                       : evenly_spaced_values(type, *min, last, static_cast<int>(count));
  } else if (thesis || has("points")) {
    values = evenly_spaced_values(type, *min, *max, points, log);
  } else {
    return Parameter::range(ctx.name, type, *min, *max, log, default_value);
  }
  if (type == ParamType::kInt && values.size() == 1 && std::holds_alternative<double>(values[0])) {
    values[0] = ParamValue{static_cast<std::int64_t>(std::llround(to_double(values[0])))};
  }
  // The thesis rule is clipped to what the target accepts.
  if (info && (info->min || info->max)) {
    std::erase_if(values, [&](const ParamValue& v) {
      const double x = to_double(v);
      return (info->min && x < *info->min) || (info->max && x > *info->max);
    });
    if (values.empty()) ctx.fail(where, "no value of the rule lies within the target's bounds");
  }
  return Parameter::values(ctx.name, type, std::move(values), default_value, log);
}

Parameter parse_entry(const EntryContext& ctx, const YAML::Node& key_node, const YAML::Node& node,
                      const ParameterInfo* info) {
  const YAML::Node entry = entry_mapping(ctx, key_node, node);
  const auto at = [&](const char* key) { return entry[key]; };
  const YAML::Node where = node.IsMap() ? node : key_node;
  const std::vector<ParamValue> listed = listed_values(ctx, entry);
  const ParamType type = entry_type(ctx, entry, where, info, listed);
  std::optional<ParamValue> default_value;
  if (const auto d = at("default")) {
    default_value = typed_value(ctx, d, type, "default");
  } else if (info) {
    default_value = convert(info->default_value, type);
  }

  check_entry_keys(ctx, entry, type, !listed.empty());
  try {
    if (!listed.empty()) {
      std::vector<ParamValue> typed;
      for (std::size_t i = 0; i < listed.size(); ++i) {
        typed.push_back(typed_value(ctx, at("values")[i], type, "value"));
      }
      bool log = false;
      if (const auto l = at("log")) log = l.as<bool>();
      return Parameter::values(ctx.name, type, std::move(typed), default_value, log);
    }
    if (type == ParamType::kBool) {
      std::optional<bool> d;
      if (default_value) d = std::get<bool>(*default_value);
      return Parameter::boolean(ctx.name, d);
    }
    if (type == ParamType::kCategorical) {
      if (!info || info->choices.empty()) ctx.fail(where, "a categorical parameter needs values");
      std::optional<std::string> d;
      if (default_value) d = std::get<std::string>(*default_value);
      return Parameter::categorical(ctx.name, info->choices, d);
    }

    return numeric_parameter(ctx, entry, where, type, default_value, info);
  } catch (const std::invalid_argument& e) {
    ctx.fail(where, e.what());
  } catch (const YAML::Exception& e) {
    ctx.fail(where, e.what());
  }
}

}  // namespace

SearchSpace search_space_from_yaml(const YAML::Node& space, const std::string& source,
                                   const ParameterListing* listing) {
  if (!space.IsMap() || space.size() == 0) {
    throw InputError(source, line_of(space),
                     "space must be a non-empty mapping of parameter names, e.g. "
                     "space: {ORBextractor.iniThFAST: {rule: thesis}}");
  }
  SearchSpace result;
  for (const auto& kv : space) {
    const std::string name = kv.first.Scalar();
    const EntryContext ctx{source, name};
    const ParameterInfo* info = nullptr;
    if (listing) {
      info = listing->find(name);
      if (!info) ctx.fail(kv.first, "the target has no parameter of this name");
    }
    if (result.find(name)) ctx.fail(kv.first, "defined twice");
    result.add(parse_entry(ctx, kv.first, kv.second, info));
  }
  return result;
}

}  // namespace slamtune
